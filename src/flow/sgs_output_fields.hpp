#pragma once
// Visualization fields of the LES / immersed-body stage as VTK cell fields (flow/vtk_writer.hpp),
// for the solver's field output: "swirl_strength" (λ_ci, 1/s), "q_criterion" (1/s²), "nu_t" (m²/s,
// when a subgrid model runs) and "solid" (body id, 0 fluid), at the centres of the interior cells
// of a block (the whole grid on one rank, this rank's piece on several). The gradients are those of
// the subgrid models (CellGradientKernel, loaded here: collective over the block's ranks). The
// callbacks read the given objects at write time: they must outlive the write_vtr() call.

#include <cstdint>
#include <vector>

#include "flow/block.hpp"
#include "flow/field.hpp"
#include "flow/vtk_writer.hpp"

namespace fast::flow {

// u: the block's velocity, ghosts valid. solid_body: per cell of the whole grid (global index
// i + nx*(j + ny*k), SolidMask::cell_body), 0 fluid, b+1 body b; null to omit. nu_t: the block's
// subgrid viscosity field; null to omit.
std::vector<VtkCellField> les_output_fields(const Block& block, const VelocityField& u,
                                            const std::vector<std::uint8_t>* solid_body, const Field* nu_t);

}  // namespace fast::flow
