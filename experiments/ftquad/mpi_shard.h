// The MPI engine of the sample-parallel commands (montecarlo, verify): shard sample indices across
// ranks in contiguous blocks, let each rank run its block with TBB threads, gather the per-sample
// results to rank 0 in index order. Rank 0 then writes exactly what a single process would have
// written, provided each result is a pure function of (seed, index) — which Rng(seed, index) and
// SimulateBatch's grouping- and thread-independence guarantee.
//
// Header-only (inline) so that every *_command.cc can include it without a library of its own.
// MPI is used only when the build found it (FTQ_WITH_MPI) AND the process was launched by mpirun
// (OMPI_COMM_WORLD_SIZE or PMIX_RANK in the environment); a plain `ftquad ...` needs no MPI
// runtime and is a world of one rank.
//
// Typical use (one round of RunRounds in study_stream.h, which montecarlo and verify call):
//
//   MpiWorld world;                                          // MPI_Init under mpirun
//   auto all = ShardAndGather<InstanceResult>(world, n, "montecarlo", [&](IndexRange r) {
//     return RunSamples(sampler, r.begin, r.end, {.threads = world.DefaultThreads()});
//   });
//   if (!all) return kExitFailure;                           // some rank failed (it said why)
//   if (world.root()) WriteOutputs(*all);                    // all n results, index order
#pragma once

#include <climits>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#if FTQ_WITH_MPI
#include <mpi.h>
#endif

namespace ftq::cli {

/// Half-open range [begin, end) of sample indices.
struct IndexRange {
  long long begin = 0, end = 0;
  long long size() const { return end - begin; }
};

/// The contiguous block of [0, n) that `rank` of `size` ranks owns: blocks in rank order, the first
/// n mod size ranks one item larger. Blocks (not round-robin) keep each rank's chunks contiguous, so
/// a rank's results are one slice of the gathered array.
inline IndexRange ShardRange(long long n, int rank, int size) {
  const long long base = n / size, extra = n % size;
  const long long begin = rank * base + std::min<long long>(rank, extra);
  return {begin, begin + base + (rank < extra ? 1 : 0)};
}

/// Integer value of an environment variable, or `fallback`.
inline long long EnvInteger(const char* name, long long fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return fallback;
  char* end = nullptr;
  const long long x = std::strtoll(v, &end, 10);
  return end != v ? x : fallback;
}

/// True when an MPI launcher started this process (Open MPI's mpirun/mpiexec, or a PMIx launcher
/// such as srun --mpi=pmix).
inline bool LaunchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

/// This process's place among the ranks. One per process (MPI can be initialised only once).
class MpiWorld {
 public:
  /// Initialises MPI (MPI_THREAD_FUNNELED: only this thread calls MPI; TBB workers never do) when
  /// launched by mpirun. Throws std::runtime_error when launched with several ranks by a build
  /// without MPI, rather than letting every rank silently redo the whole run.
  MpiWorld() {
    if (!LaunchedByMpirun()) return;
#if FTQ_WITH_MPI
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owns_mpi_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
    if (EnvInteger("OMPI_COMM_WORLD_SIZE", 1) > 1) {
      throw std::runtime_error(
          "launched by mpirun with " + std::to_string(EnvInteger("OMPI_COMM_WORLD_SIZE", 1)) +
          " ranks, but this ftquad was built without MPI (configure with -DFTQ_MPI=ON and the "
          "libopenmpi-dev package installed)");
    }
#endif
  }
  ~MpiWorld() {
#if FTQ_WITH_MPI
    if (owns_mpi_) MPI_Finalize();
#endif
  }
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  IndexRange Shard(long long n) const { return ShardRange(n, rank_, size_); }

  /// TBB threads per rank when the user gave none: this node's cores divided among the ranks
  /// placed on it (OMPI_COMM_WORLD_LOCAL_SIZE), at least 1; 0 (= all cores) outside mpirun.
  int DefaultThreads() const {
    if (size_ == 1) return 0;
    const long long local = std::max(1LL, EnvInteger("OMPI_COMM_WORLD_LOCAL_SIZE", 1));
    const long long cores = std::max(1u, std::thread::hardware_concurrency());
    return static_cast<int>(std::max(1LL, cores / local));
  }

  /// True on every rank when `ok` is true on every rank (a collective: all ranks must call it).
  bool AllOk(bool ok) const {
#if FTQ_WITH_MPI
    if (size_ > 1) {
      int mine = ok ? 1 : 0, all = 0;
      MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
      return all == 1;
    }
#endif
    return ok;
  }

  /// Rank 0's value on every rank (a collective).
  int BroadcastFromRoot(int value) const {
#if FTQ_WITH_MPI
    if (size_ > 1) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    return value;
  }
  long long BroadcastFromRoot(long long value) const {
#if FTQ_WITH_MPI
    if (size_ > 1) MPI_Bcast(&value, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
#endif
    return value;
  }

  /// Concatenates every rank's `local` (rank order) on rank 0; other ranks get an empty vector.
  /// `local` must have Shard(n).size() items. T is copied as bytes, so it must be trivially
  /// copyable (ftq::InstanceResult is). A collective.
  template <class T>
  std::vector<T> GatherToRoot(std::vector<T> local, long long n) const {
    static_assert(std::is_trivially_copyable_v<T>, "GatherToRoot copies results as bytes");
    if (static_cast<long long>(local.size()) != Shard(n).size()) {
      throw std::logic_error("GatherToRoot: rank " + std::to_string(rank_) + " has " +
                             std::to_string(local.size()) + " items, its shard " +
                             std::to_string(Shard(n).size()));
    }
    if (size_ == 1) return local;
#if FTQ_WITH_MPI
    if (n > INT_MAX) throw std::length_error("GatherToRoot: more than INT_MAX items");
    MPI_Datatype item;
    MPI_Type_contiguous(static_cast<int>(sizeof(T)), MPI_BYTE, &item);
    MPI_Type_commit(&item);
    std::vector<int> counts(size_), displs(size_);
    for (int r = 0; r < size_; ++r) {
      const IndexRange s = ShardRange(n, r, size_);
      counts[r] = static_cast<int>(s.size());
      displs[r] = static_cast<int>(s.begin);
    }
    std::vector<T> all(root() ? static_cast<size_t>(n) : 0);
    MPI_Gatherv(local.data(), static_cast<int>(local.size()), item, all.data(), counts.data(),
                displs.data(), item, 0, MPI_COMM_WORLD);
    MPI_Type_free(&item);
    return all;
#else
    return local;
#endif
  }

 private:
  int rank_ = 0, size_ = 1;
  bool owns_mpi_ = false;
};

/// Runs `work(range)` (returning std::vector<T> with range.size() items, in index order) on this
/// rank's shard of [0, n) and gathers everything to rank 0: there it returns all n items in index
/// order, elsewhere an empty vector. When `work` throws on any rank, that rank prints
/// "ftquad <command> (rank r): <what>" and every rank returns nothing (no rank is left waiting in
/// the gather).
template <class T, class Work>
std::optional<std::vector<T>> ShardAndGather(const MpiWorld& world, long long n,
                                             const std::string& command, Work&& work) {
  std::vector<T> local;
  bool ok = true;
  try {
    local = work(world.Shard(n));
    if (static_cast<long long>(local.size()) != world.Shard(n).size()) {
      throw std::logic_error("work returned " + std::to_string(local.size()) + " items for a shard of " +
                             std::to_string(world.Shard(n).size()));
    }
  } catch (const std::exception& e) {
    std::cerr << "ftquad " << command << " (rank " << world.rank() << "): " << e.what() << '\n';
    ok = false;
  }
  if (!world.AllOk(ok)) return std::nullopt;
  return world.GatherToRoot(std::move(local), n);
}

}  // namespace ftq::cli
