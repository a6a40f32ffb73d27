#pragma once
// The MPI communicator behind a Block's Reducer (flow/block.hpp), for the code that talks MPI
// itself (block.cpp, poisson_pencil.cpp). Included only by .cpp files: MPI stays out of the
// headers the kernels and drivers see.

#include <mpi.h>

#include <cstddef>

namespace fast::flow {

struct Communicator {
  MPI_Comm comm = MPI_COMM_NULL;
  int size = 1, rank = 0;
  mutable std::size_t halo_bytes_sent = 0;  // by exchange_halos on this rank, to other ranks
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;
  explicit Communicator(MPI_Comm c) : comm(c) {
    MPI_Comm_size(comm, &size);
    MPI_Comm_rank(comm, &rank);
  }
  // Frees the communicator unless MPI has been finalised already.
  ~Communicator() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Comm_free(&comm);
  }
};

}  // namespace fast::flow
