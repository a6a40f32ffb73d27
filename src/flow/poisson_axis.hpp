#pragma once
// The 1-D pieces of the pressure Poisson solver (poisson.hpp): the MAC operator of one direction,
// its closed-form spectra for uniform widths, and its eigen-decomposition for any widths.
//
// Conventions: n cells of widths w_i [m]; centre distances h_{i+1/2} = (w_i + w_{i+1})/2 [m];
//   (L p)_i = upper_i (p_{i+1} - p_i) + lower_i (p_{i-1} - p_i)   [unit/m^2]
//   upper_i = 1/(h_{i+1/2} w_i), lower_i = 1/(h_{i-1/2} w_i) [1/m^2]; a Neumann end has the
//   coefficient through its end face 0; periodic wraps (p_{-1} = p_{n-1}, p_n = p_0).

#include <mutex>
#include <vector>

namespace fast::flow::poisson_detail {

// FFTW's planner is not thread-safe: every plan creation and destruction in the process goes
// through this lock; fftw_threads_once() initialises FFTW's threads once.
std::mutex& fftw_planner_mutex();
void fftw_threads_once();

// Face coefficients of L per cell (both n long), see above.
struct AxisCoefficients {
  std::vector<double> lower;  // [1/m^2]
  std::vector<double> upper;  // [1/m^2]
};
AxisCoefficients axis_coefficients(const std::vector<double>& widths, bool periodic);

// True when all widths equal their mean to a relative 1e-12 (then the FFT/DCT spectra apply).
bool widths_uniform(const std::vector<double>& widths);

// Eigenvalues [1/m^2] of the uniform operator (spacing h [m], n cells) in FFTW's bases:
//   periodic, halfcomplex order (R2HC): -(4/h^2) sin^2(pi m / n), m = 0..n-1;
//   Neumann, DCT-II order (REDFT10):    -(4/h^2) sin^2(pi m / (2n)).
std::vector<double> uniform_eigenvalues(int n, double h, bool periodic);

// Eigen-decomposition of L = W^-1 D via the symmetric S = W^-1/2 D W^-1/2 = Q Lambda Q^T:
// L = (W^-1/2 Q) Lambda (Q^T W^1/2). Matrices column-major.
//
// Mirror-symmetric widths (w_i = w_{n-1-i}): S commutes with the reversal, so its eigenvectors
// are even or odd about the middle. With the fold u_e[i] = f_i + f_{n-1-i} (i < n_odd),
// u_e[middle] = f_middle (n odd), u_o[i] = f_i - f_{n-1-i}, the transform splits into an even
// block (n_even = ceil(n/2)) and an odd block (n_odd = floor(n/2)), half the dgemm work:
//   transformed[0, n_even)  = forward   * u_e,   transformed[n_even, n) = forward_odd * u_o,
//   u_e = inverse * transformed[0, n_even),      u_o = inverse_odd * transformed[n_even, n),
//   physical_i = u_e[i] + u_o[i],  physical_{n-1-i} = u_e[i] - u_o[i],  physical_middle = u_e[middle].
struct AxisEigen {
  std::vector<double> eigenvalues;  // Lambda [1/m^2], n, in transformed order; the zero one exactly 0
  int zero_mode = 0;                // index of the zero eigenvalue (the largest)
  bool mirrored = false;            // split into even and odd blocks (see above)
  int n_even = 0;                   // rows of `forward` (n when not mirrored)
  std::vector<double> forward;      // Q^T W^1/2 (n x n), or the even block (n_even x n_even) [m^1/2]
  std::vector<double> inverse;      // W^-1/2 Q (n x n), or the even block [m^-1/2]
  std::vector<double> forward_odd;  // mirrored: the odd block (n_odd x n_odd)
  std::vector<double> inverse_odd;  // mirrored: the odd block
};
// allow_mirror: use the even/odd split when the widths are mirror-symmetric to 1e-12 relative.
AxisEigen axis_eigen(const std::vector<double>& widths, bool periodic, bool allow_mirror);

// True when w_i = w_{n-1-i} to a relative 1e-12 for all i.
bool widths_mirrored(const std::vector<double>& widths);

}  // namespace fast::flow::poisson_detail
