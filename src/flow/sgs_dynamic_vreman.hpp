#pragma once
// The dynamic global coefficient of the Vreman model (You & Moin, Phys. Fluids 19, 065110, 2007).
// One coefficient C for the whole domain from the global equilibrium of the subgrid-scale and the
// viscous dissipation: the total dissipation ⟨ν α:α + 2 C Π S:S⟩ taken to be the same at the grid
// and the test-filter level. With α_ij = ∂ū_j/∂x_i, S̄ = (α + αᵀ)/2 at the grid level, α̃, S̃ their
// test-filtered values, Π^g = Π(α, Δ_m) and Π^t = Π(α̃, Δ̃_m) the Vreman operator (sgs_vreman.hpp)
// with Δ̃_m = r Δ_m, and ⟨·⟩ the volume average over the fluid cells:
//   C = −(ν/2) ⟨(α_ij α_ij)~ − α̃_ij α̃_ij⟩ / ⟨(Π^g S̄_ij S̄_ij)~ − Π^t S̃_ij S̃_ij⟩,
// clipped at zero (C = 0 also when the denominator is not negative). (The same formula is what
// the public implementations of the model evaluate, e.g. the 4C/BACI fluid code and the
// OpenFOAM "dynamic Vreman" model of A. Passalacqua.) It is not the Germano-identity contraction
// −⟨L_ij S̃_ij⟩/(2⟨M_ij S̃_ij⟩), the global-coefficient procedure of Park, Lee, Lee & Choi (Phys.
// Fluids 18, 125109, 2006).
// Properties: a velocity field with a uniform gradient (any linear field: uniform flow, solid-body
// rotation, pure shear, strain) has a zero numerator, so C = 0; a field whose gradient has rank
// <= 1 everywhere (unidirectional shear u(y, z) e_x) has Π^g = Π^t = 0, a zero denominator, C = 0.
// One global average — no homogeneous direction, no local clipping or smoothing — is what makes
// the procedure usable around immersed bodies.
//
// Test filter: the tensor product of the three-point filter (1/4, 1/2, 1/4) in index space (width
// ratio r = 2 on a uniform grid), wrapped on periodic axes and truncated (weights renormalized) at the
// other domain edges; solid cells are filtered like fluid ones (their velocity is the body's) but left
// out of the averages. On a block of a decomposition (flow/block.hpp) the 11 filtered quantities are
// first evaluated on the block's cells, their halos exchanged (the neighbours' cells, or the
// periodic image on one rank), then filtered x, y, z with the filter reaching across every block face
// that is not a bounded domain face; the sums go through the block's Reducer. Memory: the 11
// quantities on the ghosted block (88 B per cell) and three x–y planes.
//
// Input: per interior cell (i, j, k) of the block the cell-centred gradient α_ij = ∂u_j/∂x_i (1/s),
// either from a plain array (index i + nx*(j + ny*k)) or from a callback (e.g. computed on the fly
// from a staggered field).

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "flow/block.hpp"
#include "flow/field.hpp"
#include "flow/sgs_vreman.hpp"

namespace fast::flow {

struct DynamicVremanInput {
  // this rank's cells (local counts, periodicity, domain faces, neighbours, reducer; the metrics
  // are not read)
  Block block;
  std::span<const double> dx, dy, dz;   // m, widths of the block's cells (sizes local[0], [1], [2])
  std::span<const std::uint8_t> fluid;  // 1 = fluid (averaged), index i + nx*(j + ny*k); empty: every cell
  std::function<GradientTensor(int i, int j, int k)> sample;  // α of an interior cell of the block, 1/s
  // Optional, faster: α of every cell of row (j, k) into row[0..nx), the same values as sample();
  // row_work holds nx tensors per OpenMP thread for it.
  std::function<void(int j, int k, GradientTensor* row)> sample_row;
  std::span<GradientTensor> row_work;
};

struct DynamicVremanOptions {
  double viscosity = 0;            // ν, m²/s (molecular, kinematic; > 0)
  double test_filter_ratio = 2.0;  // Δ̃_m / Δ_m
};

struct DynamicVremanResult {
  double coefficient = 0;  // C after clipping (>= 0)
  double raw = 0;          // −(ν/2) numerator / denominator before clipping (0 when the denominator is 0)
  double numerator = 0;    // ⟨(α:α)~ − α̃:α̃⟩, 1/s² (volume average over fluid cells; >= 0)
  double denominator = 0;  // ⟨(Π^g S̄:S̄)~ − Π^t S̃:S̃⟩, m²/s³
  bool clipped = false;
};

// Collective over the block's ranks (the same C on every rank). `work`: the 11 ghosted fields,
// kept by the caller between calls (resized here); null: allocated for this call.
DynamicVremanResult dynamic_vreman_coefficient(const DynamicVremanInput& input,
                                               const DynamicVremanOptions& options = {},
                                               std::vector<Field>* work = nullptr);

// Convenience: the input of the whole grid on one rank from a plain cell array of gradients.
DynamicVremanInput dynamic_vreman_input(const CellGradients& g, std::array<bool, 3> periodic,
                                        std::span<const std::uint8_t> fluid = {});

}  // namespace fast::flow
