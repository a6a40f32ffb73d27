// The pencil Poisson solver on one rank (the MPI runs: mpi_poisson_pencil.cpp) against the
// serial PoissonSolver, a second implementation of the same discrete problem (fused FFTW plans,
// Thomas solves), for every periodic/Neumann mix with uniform and stretched directions; and the
// discrete residual of its solution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "flow/poisson_pencil.hpp"
#include "poisson_pencil_cases.hpp"

using namespace fast::flow;
using namespace fast::flow::test;

TEST(PoissonPencil, OneRankMatchesTheSerialSolverForEveryBoundaryMix) {
  for (int mask = 0; mask < 8; ++mask)
    for (int stretch : {0, 7, 5}) {
      const PencilCase c = pencil_case(mask, stretch);
      const Block b = Block::whole(c.grid, c.periodic);
      PencilPoisson pencil(c.axes, b);
      PoissonSolver serial(c.axes, PoissonOptions{.planning = PoissonPlanning::estimate, .threads = 1});
      const int nx = c.grid.n(0), ny = c.grid.n(1), nz = c.grid.n(2);
      std::vector<double> f(pencil.local_size());
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) f[i + nx * (j + ny * k)] = pencil_rhs(i, j, k);
      std::vector<double> p = f, q = f;
      pencil.solve(p);
      serial.solve(q);
      double scale = 0, diff = 0;
      for (std::size_t n = 0; n < p.size(); ++n) {
        scale = std::max(scale, std::abs(q[n]));
        diff = std::max(diff, std::abs(p[n] - q[n]));
      }
      EXPECT_LT(diff, 1e-11 * scale) << "mask " << mask << " stretch " << stretch << ": " << pencil.method();
      EXPECT_LT(serial.residual_max(p, f), 1e-9) << "mask " << mask << " stretch " << stretch;
    }
}

TEST(PoissonPencil, OneRankSendsNothing) {
  const PencilCase c = pencil_case(1, 0);
  PencilPoisson pencil(c.axes, Block::whole(c.grid, c.periodic));
  EXPECT_EQ(pencil.bytes_sent_per_solve(), 0u);
}
