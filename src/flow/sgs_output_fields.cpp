#include "flow/sgs_output_fields.hpp"

#include <memory>

#include "flow/sgs_gradient_kernel.hpp"
#include "flow/sgs_vortex_criteria.hpp"

namespace fast::flow {

std::vector<VtkCellField> les_output_fields(const Block& block, const VelocityField& u,
                                            const std::vector<std::uint8_t>* solid, const Field* nu_t) {
  auto kernel = std::make_shared<CellGradientKernel>(block);
  kernel->load(block, u);
  const VelocityField* vel = &u;
  std::vector<VtkCellField> f;
  f.push_back(VtkCellField{"swirl_strength", 1, [kernel, vel](std::size_t i, std::size_t j, std::size_t k, int) {
                             return swirl_strength(kernel->gradient(*vel, int(i), int(j), int(k)));
                           }});
  f.push_back(VtkCellField{"q_criterion", 1, [kernel, vel](std::size_t i, std::size_t j, std::size_t k, int) {
                             return q_criterion(kernel->gradient(*vel, int(i), int(j), int(k)));
                           }});
  if (nu_t)
    f.push_back(VtkCellField{"nu_t", 1, [nu_t](std::size_t i, std::size_t j, std::size_t k, int) {
                               return (*nu_t)(int(i), int(j), int(k));
                             }});
  if (solid) {
    const auto nx = static_cast<std::size_t>(block.global[0]), ny = static_cast<std::size_t>(block.global[1]);
    const std::array<std::size_t, 3> o{static_cast<std::size_t>(block.offset[0]),
                                       static_cast<std::size_t>(block.offset[1]),
                                       static_cast<std::size_t>(block.offset[2])};
    f.push_back(VtkCellField{"solid", 1, [solid, nx, ny, o](std::size_t i, std::size_t j, std::size_t k, int) {
                               return static_cast<double>((*solid)[(i + o[0]) + nx * ((j + o[1]) + ny * (k + o[2]))]);
                             }});
  }
  return f;
}

}  // namespace fast::flow
