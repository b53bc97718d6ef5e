#include "sph/cell_grid.h"

#include <omp.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sph/kernels.h"

namespace geohazard::sph {

KernelType kernel_type(const std::string& name) {
  if (name == "wendland_c2") return KernelType::wendland_c2;
  if (name == "cubic_spline") return KernelType::cubic_spline;
  throw std::invalid_argument("unknown kernel " + name);
}

void CellGrid::setup(int dim, const std::array<double, 3>& lower,
                     const std::array<double, 3>& upper, double cell_size) {
  dim_ = dim;
  lower_ = lower;
  upper_ = upper;
  cell_size_ = cell_size;
  inv_cell_size_ = 1.0 / cell_size;
  std::size_t total = 1;
  for (int d = 0; d < 3; ++d) {
    n_[d] = d < dim ? std::max(1, static_cast<int>(std::ceil((upper[d] - lower[d]) * inv_cell_size_)))
                    : 1;
    total *= static_cast<std::size_t>(n_[d]);
  }
  if (total > (1u << 30)) throw std::invalid_argument("cell grid too large");
  start_.assign(total + 1, 0);
  count_.assign(total + 1, 0);
}

std::size_t CellGrid::sort(ParticleSet& particles) {
  const std::size_t n = particles.size();
  const std::int32_t n_cells = static_cast<std::int32_t>(start_.size() - 1);
  cell_of_.resize(n);
  const double* x = particles.data(Field::position);
  std::int32_t* kind = particles.kind();
  const int dim = dim_;
  std::size_t newly_removed = 0;
#pragma omp parallel for schedule(static) reduction(+ : newly_removed)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] == Kind::removed) {
      cell_of_[i] = n_cells;
      continue;
    }
    std::int32_t c = 0, stride = 1;
    bool inside = true;
    for (int d = 0; d < dim; ++d) {
      const double s = (x[dim * i + d] - lower_[d]) * inv_cell_size_;
      // NaN fails the comparisons and is treated as outside; the stability watch reports it.
      // The last cell may reach past the box: the box face itself is the limit.
      if (!(s >= 0.0 && s < n_[d] && x[dim * i + d] < upper_[d])) {
        inside = false;
        break;
      }
      c += static_cast<std::int32_t>(s) * stride;
      stride *= n_[d];
    }
    if (!inside) {
      kind[i] = Kind::removed;
      ++newly_removed;
      c = n_cells;
    }
    cell_of_[i] = c;
  }

  // Stable counting sort of particle indices by cell: the order inside a cell is the previous
  // order, so the result depends only on the state, never on the thread count. In parallel:
  // each thread counts the cells of its own block of particles, thread t's particles of a cell
  // go after those of the threads before it (blocks are in index order), and each thread then
  // scatters its block in order. The permutation is that of the serial sort for any number of
  // threads.
  const std::size_t n_slots = start_.size();  // n_cells + 1: the last one holds the removed
  order_.resize(n);
  bool identity = true;
#pragma omp parallel
  {
    const std::size_t n_threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    thread_count_.assign(n_threads * n_slots, 0u);
    // (implicit barrier)
    const std::size_t b = n * t / n_threads, e = n * (t + 1) / n_threads;
    std::uint32_t* mine = thread_count_.data() + t * n_slots;
    for (std::size_t i = b; i < e; ++i) ++mine[cell_of_[i]];
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < n_slots; ++c) {
      std::uint32_t total = 0;
      for (std::size_t u = 0; u < n_threads; ++u) total += thread_count_[u * n_slots + c];
      count_[c] = total;
    }
#pragma omp single
    {
      std::uint32_t running = 0;
      for (std::size_t c = 0; c < n_slots; ++c) {
        start_[c] = running;
        running += count_[c];
      }
    }
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < n_slots; ++c) {
      std::uint32_t next = start_[c];
      for (std::size_t u = 0; u < n_threads; ++u) {
        const std::uint32_t k = thread_count_[u * n_slots + c];
        thread_count_[u * n_slots + c] = next;
        next += k;
      }
    }
    for (std::size_t i = b; i < e; ++i) order_[mine[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
#pragma omp barrier
#pragma omp for schedule(static) reduction(&& : identity)
    for (std::size_t k = 0; k < n; ++k) identity = identity && order_[k] == k;
  }

  if (!identity) {
    particles.permute(order_);
    cell_scratch_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) cell_scratch_[k] = cell_of_[order_[k]];
    cell_of_.swap(cell_scratch_);
  }
  // start_[n_cells] is where the removed particles begin.
  particles.set_n_active(start_[n_cells]);
  return newly_removed;
}

std::size_t CellGrid::bytes() const {
  return (start_.capacity() + order_.capacity() + count_.capacity() + thread_count_.capacity()) *
             sizeof(std::uint32_t) +
         (cell_of_.capacity() + cell_scratch_.capacity()) * sizeof(std::int32_t);
}

}  // namespace geohazard::sph
