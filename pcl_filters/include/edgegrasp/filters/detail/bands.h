/**
 * \file bands.h
 * \brief Internal: work on bands of consecutive items (rows of a frame, candidate
 * pairs) shared out to a kept pool of threads. Results gathered per band and joined in
 * band order are the same for any number of threads.
 */
#pragma once

#include <edgegrasp/filters/edge_params.h>

#include <cstddef>
#include <functional>
#include <vector>

namespace edgegrasp {
namespace filters {
namespace detail {

/** How a frame is cut into bands of rows and how many threads run them. */
struct Bands {
  int count = 1;
  int threads = 1;
};

/** EdgeParams::threads threads (0 = one per hardware thread); one band on one thread,
 * else four bands a thread (uneven frames balance), at most one per 16 rows. */
Bands
bandsFor(const EdgeParams& p, int h);

/** Runs fn(v0, v1, band) on bands.count consecutive ranges covering [0, h) (rows, or
 * any items) on bands.threads threads (the calling one among them): each thread its
 * own share of consecutive bands, the same in every call, then any band not yet begun;
 * returns when all are done, rethrowing the first exception any of them threw. The
 * ranges depend on h and the count only, so results gathered per band and joined in
 * band order do not depend on the threads. */
void
forEachBand(int h, const Bands& bands, const std::function<void(int, int, int)>& fn);

/** A band's own list while it fills it: parts[band]'s storage moves into a vector on
 * this thread's stack, fn fills that, and it moves back. Lists side by side in `parts`
 * share cache lines, and every push_back writes its list's end: two threads pushing
 * into neighbouring lists would pass the line back and forth on every push (with two
 * threads the labeller ran no faster than with one). */
template <class Fn>
void
withBandList(std::vector<std::vector<std::size_t>>& parts, int band, Fn&& fn)
{
  std::vector<std::size_t> mine;
  mine.swap(parts[static_cast<std::size_t>(band)]);
  fn(mine);
  mine.swap(parts[static_cast<std::size_t>(band)]);
}

/** Joins the first `bands` lists of `parts` in order into `out`. */
void
joinBands(const std::vector<std::vector<std::size_t>>& parts, int bands,
          std::vector<std::size_t>& out);

/** `threads` threads (0 = one per hardware thread) over n items: four bands a thread,
 * at least `min_items` items a band. */
Bands
bandsForItems(int threads, std::size_t n, std::size_t min_items);

} // namespace detail
} // namespace filters
} // namespace edgegrasp
