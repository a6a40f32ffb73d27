#pragma once
// The subgrid models behind the solver's EddyViscosityModel interface (flow/hooks.hpp):
//   VremanModel   ν_t = c Π (sgs_vreman.hpp), c fixed (default 0.07) or, with dynamic = true, the
//                 global coefficient of You & Moin (sgs_dynamic_vreman.hpp) recomputed every
//                 `update_every` calls (3 = once per RK3 step);
//   ν_t = 0 in solid cells (set_solid_cells, from the immersed-body masks) and those cells are left out
//   of the dynamic average. Both run on a rank's block (flow/block.hpp): the gradient kernel and the
//   dynamic procedure exchange halos and reduce over the block's ranks. "No model" (DNS) is simply no
//   EddyViscosityModel at all.
// The cell-centred gradient of the staggered velocity, cell_gradient(), is also what the swirl
// strength and Q-criterion outputs use:
//   ∂u_d/∂x_d  = (u_d(c) − u_d(c − e_d)) / w_d              (exact difference across the cell)
//   ∂u_j/∂x_i  = central difference along i of the cell-centred u_j = (u_j(c) + u_j(c − e_j)) / 2,
//                one-sided at non-periodic domain edges, wrapped on periodic axes.
// It reads only interior values and the low domain-face slot (index −1) of each component, so it
// needs no corner ghosts. The models evaluate the same gradient through CellGradientKernel
// (sgs_gradient_kernel.hpp), with a work array of the three cell-centred velocities (24 B per cell).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flow/field.hpp"
#include "flow/grid.hpp"
#include "flow/hooks.hpp"
#include "flow/rotating_frame.hpp"
#include "flow/sgs_dynamic_vreman.hpp"
#include "flow/sgs_gradient_kernel.hpp"
#include "flow/sgs_vreman.hpp"

namespace fast::flow {

// α_ij = ∂u_j/∂x_i at the centre of interior cell (i, j, k) (1/s).
GradientTensor cell_gradient(const Grid& grid, const VelocityField& u, int i, int j, int k);
// Cell-centred velocity (mean of the two faces), m/s.
std::array<double, 3> cell_centre_velocity(const Grid& grid, const VelocityField& u, int i, int j, int k);

struct VremanSettings {
  double constant = vreman_default_constant;  // c of the fixed model; ignored when dynamic
  bool dynamic = false;
  double test_filter_ratio = 2.0;  // dynamic: Δ̃/Δ
  int update_every = 3;            // dynamic: recompute C every this many compute() calls
};

class VremanModel : public EddyViscosityModel {
 public:
  explicit VremanModel(VremanSettings settings);
  std::string name() const override { return settings_.dynamic ? "dynamic-vreman" : "vreman"; }
  // The molecular kinematic viscosity ν (m²/s) the dynamic procedure needs (You & Moin's C ∝ ν).
  void set_viscosity(double nu) { viscosity_ = nu; }
  // Solid cells (1) of the block's interior, index i + nx*(j + ny*k) in local indices; empty: all fluid.
  void set_solid_cells(std::vector<std::uint8_t> solid) { solid_ = std::move(solid); }
  // In a frame turning at Ω (rad/s; flow/rotating_frame.hpp): the model sees the gradient of the
  // inertial frame, ∇u + W(Ω).
  void set_frame_rotation(const std::array<double, 3>& omega) {
    frame_gradient_ = frame_gradient(omega);
    if (gradients_) gradients_->set_offset(frame_gradient_);
  }
  void compute(const Block& block, const VelocityField& velocity, Field& nu_t) override;
  // The coefficient used by the last compute() and, when dynamic, the last procedure's result.
  double coefficient() const override { return coefficient_; }
  const DynamicVremanResult& last_dynamic() const { return last_; }

 private:
  VremanSettings settings_;
  std::vector<std::uint8_t> solid_;
  std::vector<std::uint8_t> fluid_;  // dynamic: 1 - solid (built once)
  double coefficient_;
  double viscosity_ = 0;
  DynamicVremanResult last_{};
  long long calls_ = 0;
  std::optional<CellGradientKernel> gradients_;  // built for the block of the first compute()
  std::vector<GradientTensor> row_work_;         // one row of gradients per OpenMP thread
  void reserve_rows(int nx);
  std::vector<Field> dynamic_work_;  // dynamic: the procedure's 11 ghosted fields
  GradientTensor frame_gradient_{};  // W of the frame's rotation (zero: inertial)
};

}  // namespace fast::flow
