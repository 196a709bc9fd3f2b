// The scratch buffers and image helpers the edge-labelling stages share.
#include <edgegrasp/filters/detail/edge_stages.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

namespace edgegrasp {
namespace filters {
namespace detail {

Workspace&
workspace()
{
  thread_local Workspace ws;
  return ws;
}

Bands
bandsForItems(int threads, std::size_t n, std::size_t min_items)
{
  int t = threads;
  if (t == 0)
    t = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Bands b;
  const std::size_t most =
      std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_items));
  b.count = t <= 1 ? 1
                   : static_cast<int>(
                         std::min<std::size_t>(4 * static_cast<std::size_t>(t), most));
  b.threads = std::max(1, std::min(t, b.count));
  return b;
}

Bands
bandsFor(const EdgeParams& p, int h)
{
  return bandsForItems(p.threads, h < 0 ? 0 : static_cast<std::size_t>(h), 16);
}

namespace {

// The labeller's worker threads, started on first use and kept: a frame runs about 16
// banded sections, and starting a thread costs about 60 us on the project's machine.
// Between sections a worker spins briefly (the next section usually follows within
// microseconds), then sleeps. One caller at a time; a band that calls forEachBand
// again runs its bands itself. A forked child starts a pool of its own.
class BandPool {
public:
  static BandPool&
  get()
  {
    static std::mutex guard;
    static BandPool* pool = nullptr;
    static pid_t owner = 0;
    std::lock_guard<std::mutex> lock(guard);
    const pid_t me = ::getpid();
    if (!pool || owner != me) {
      pool = new BandPool; // a forked child's copy of the old one has no threads: left
      owner = me;
    }
    return *pool;
  }

  // job(b) for b in [0, count), shared between this thread and workers 0 .. threads
  // − 2 (fewer when no more threads can be started: none means all here; take() says
  // who runs which). Throws nothing once the section is published.
  void
  run(int count, int threads, const std::function<void(int)>& job)
  {
    std::lock_guard<std::mutex> one_caller(caller_);
    int helpers = threads - 1;
    try {
      while (static_cast<int>(threads_.size()) < helpers)
        threads_.emplace_back(
            [this, k = static_cast<int>(threads_.size())] { work(k); });
    } catch (...) {
      helpers = static_cast<int>(threads_.size());
    }
    // The flags of the bands (no worker reads them between sections).
    if (helpers > 0 && claimed_.size() < static_cast<std::size_t>(count)) {
      try {
        claimed_ = std::vector<std::atomic<bool>>(static_cast<std::size_t>(count));
      } catch (...) {
        helpers = 0; // no memory for them: the bands run here
      }
    }
    if (helpers == 0) {
      for (int b = 0; b < count; ++b)
        job(b);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &job;
      count_ = count;
      helpers_ = helpers;
      for (int b = 0; b < count; ++b)
        claimed_[static_cast<std::size_t>(b)].store(false, std::memory_order_relaxed);
      remaining_.store(helpers, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    take(job, count, 0, helpers + 1);
    if (!spinUntil([&] { return remaining_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock<std::mutex> lock(m_);
      done_.wait(lock, [&] { return remaining_.load(std::memory_order_acquire) == 0; });
    }
  }

private:
  // Participant `who` of `of` (0: the caller) runs its own share of the bands, the
  // same rows in every section of a frame, so that the rows a thread wrote stay in its
  // core's cache for its next section: with bands taken first come, first served, a
  // band's rows went back and forth between the cores (on the project's machine every
  // stage that read another core's rows ran 1.5–3.5 times slower, and two threads were
  // no faster than one). Then it helps with the bands not yet started.
  void
  take(const std::function<void(int)>& job, int count, int who, int of)
  {
    const int first = static_cast<int>(static_cast<long long>(count) * who / of);
    const int last = static_cast<int>(static_cast<long long>(count) * (who + 1) / of);
    for (int b = first; b < last && claim(b); ++b)
      job(b);
    // From the end: the bands another thread will come to last.
    for (int b = count - 1; b >= 0; --b)
      if (claim(b))
        job(b);
  }

  // Whether this thread is the first to ask for band b of the section.
  bool
  claim(int b)
  {
    return !claimed_[static_cast<std::size_t>(b)].exchange(true,
                                                           std::memory_order_acq_rel);
  }

  template <class Ready>
  static bool
  spinUntil(Ready ready)
  {
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::microseconds(200);
    for (int k = 0;; ++k) {
      if (ready())
        return true;
      if ((k & 63) == 63 && std::chrono::steady_clock::now() > until)
        return false;
    }
  }

  void
  work(int index)
  {
    std::uint64_t seen = 0;
    for (;;) {
      auto fresh = [&] {
        return generation_.load(std::memory_order_acquire) != seen;
      };
      spinUntil(fresh);
      // The section's number and its job are read together, under the lock they were
      // published under: a worker late for one section must not take the next one's
      // job for it (and so join the next one twice).
      const std::function<void(int)>* job;
      int count, helpers;
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, fresh);
        seen = generation_.load(std::memory_order_relaxed);
        job = job_;
        count = count_;
        helpers = helpers_;
      }
      if (index >= helpers)
        continue;
      take(*job, count, index + 1, helpers + 1);
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(m_);
        done_.notify_one();
      }
    }
  }

  std::mutex caller_, m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  const std::function<void(int)>* job_ = nullptr;
  int count_ = 0, helpers_ = 0;
  /** Per band of the section: taken by some thread. */
  std::vector<std::atomic<bool>> claimed_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> remaining_{0};
};

thread_local bool in_band = false;

} // namespace

void
forEachBand(int h, const Bands& bands_in, const std::function<void(int, int, int)>& fn)
{
  const int bands = std::max(1, bands_in.count);
  auto range = [&](int b) {
    return std::pair<int, int>(
        static_cast<int>(static_cast<long long>(h) * b / bands),
        static_cast<int>(static_cast<long long>(h) * (b + 1) / bands));
  };
  if (bands == 1) {
    fn(0, h, 0);
    return;
  }
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(bands));
  const std::function<void(int)> band = [&](int b) {
    const bool outer = in_band;
    in_band = true;
    try {
      const auto [v0, v1] = range(b);
      fn(v0, v1, b);
    } catch (...) {
      failed[static_cast<std::size_t>(b)] = std::current_exception();
    }
    in_band = outer;
  };
  const int threads = std::min(bands, std::max(1, bands_in.threads));
  if (in_band || threads == 1) {
    for (int b = 0; b < bands; ++b)
      band(b);
  }
  else {
    BandPool* pool = nullptr;
    try {
      pool = &BandPool::get();
    } catch (...) {
      // No pool to be had (memory): the bands run here, in order.
    }
    if (pool)
      pool->run(bands, threads, band);
    else
      for (int b = 0; b < bands; ++b)
        band(b);
  }
  for (const std::exception_ptr& e : failed)
    if (e)
      std::rethrow_exception(e);
}

void
joinBands(const std::vector<std::vector<std::size_t>>& parts, int bands,
          std::vector<std::size_t>& out)
{
  out.clear();
  for (int b = 0; b < bands; ++b)
    out.insert(out.end(), parts[static_cast<std::size_t>(b)].begin(),
               parts[static_cast<std::size_t>(b)].end());
}

namespace {

// The eight bytes (0 or 1) of every byte value, in bit order.
struct ByteBits {
  std::uint8_t bytes[256][8];
  constexpr ByteBits() : bytes{}
  {
    for (int v = 0; v < 256; ++v)
      for (int b = 0; b < 8; ++b)
        bytes[v][b] = static_cast<std::uint8_t>((v >> b) & 1);
  }
};
constexpr ByteBits kByteBits;

} // namespace

namespace {

// flagCodes' loop, on plain values so that it vectorizes.
EDGEGRASP_ROW_KERNEL std::size_t
flagCodeKernel(const std::uint32_t* __restrict labels, std::uint32_t mask,
               std::uint8_t* __restrict codes, std::size_t n)
{
  std::size_t count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint8_t code = static_cast<std::uint8_t>(labels[k] & mask);
    codes[k] = code;
    count += code != 0;
  }
  return count;
}

} // namespace

std::size_t
flagCodes(const std::uint32_t* labels, std::uint32_t mask, std::uint8_t* codes,
          std::size_t n)
{
  return flagCodeKernel(labels, mask, codes, n);
}

void
appendFlagged(const std::uint32_t* labels, std::size_t i0, std::size_t i1,
              std::uint32_t mask, std::vector<std::size_t>& out)
{
  forEachFlagged(labels, i0, i1, mask,
                 [&out](std::size_t i, std::uint8_t) { out.push_back(i); });
}

void
unpackBits(std::uint64_t word, std::uint8_t* d, int n)
{
  int b = 0;
  for (; b + 8 <= n; b += 8)
    std::memcpy(d + b, kByteBits.bytes[(word >> b) & 0xFFu], 8);
  for (; b < n; ++b)
    d[b] = static_cast<std::uint8_t>((word >> b) & 1u);
}

void
dilateBits(const std::vector<std::uint64_t>& in, int w, int h, int r,
           std::vector<std::uint8_t>& out, Workspace& ws, const Bands& bands)
{
  const int nw = bitWords(w);
  const std::uint64_t last =
      (w % 64) ? (std::uint64_t(1) << (w % 64)) - 1 : ~std::uint64_t(0);
  // Rows: every pixel ORs in its neighbours up to r either side (shifts by k across
  // word boundaries; what moves past the last pixel is masked off).
  std::vector<std::uint64_t>& rows = ws.bits_tmp;
  rows.resize(static_cast<std::size_t>(nw) * h);
  out.resize(static_cast<std::size_t>(w) * h);
  forEachBand(h, bands, [&, w, h, r, nw, last](int v0, int v1, int) {
    for (int v = v0; v < v1; ++v) {
      const std::uint64_t* src = &in[static_cast<std::size_t>(v) * nw];
      std::uint64_t* dst = &rows[static_cast<std::size_t>(v) * nw];
      if (r < 64) {
        // Shifts within a word and its two neighbours (0 past the row's ends), the
        // word's OR in a register: no branch, no store until the word is done.
        for (int j = 0; j < nw; ++j) {
          const std::uint64_t cur = src[j], prev = j > 0 ? src[j - 1] : 0,
                              next = j + 1 < nw ? src[j + 1] : 0;
          std::uint64_t m = cur;
          for (int k = 1; k <= r; ++k)
            m |= (cur << k) | (prev >> (64 - k)) | (cur >> k) | (next << (64 - k));
          dst[j] = m;
        }
        dst[nw - 1] &= last;
        continue;
      }
      for (int j = 0; j < nw; ++j)
        dst[j] = src[j];
      for (int k = 1; k <= r && k < w; ++k) {
        const int q = k / 64, b = k % 64;
        for (int j = 0; j < nw; ++j) {
          std::uint64_t m = 0;
          // Toward higher u: pixel u lands on u + k.
          if (j - q >= 0)
            m |= src[j - q] << b;
          if (b && j - q - 1 >= 0)
            m |= src[j - q - 1] >> (64 - b);
          // Toward lower u: pixel u lands on u − k.
          if (j + q < nw)
            m |= src[j + q] >> b;
          if (b && j + q + 1 < nw)
            m |= src[j + q + 1] << (64 - b);
          dst[j] |= m;
        }
      }
      dst[nw - 1] &= last;
    }
  });
  // Columns: the OR of the rows within r, then unpacked to bytes (after every row is
  // done: a band reads its neighbours' rows).
  forEachBand(h, bands, [&, w, h, r, nw](int v0, int v1, int) {
    std::vector<std::uint64_t> acc(static_cast<std::size_t>(nw));
    for (int v = v0; v < v1; ++v) {
      std::fill(acc.begin(), acc.end(), 0);
      for (int k = std::max(0, v - r); k <= std::min(h - 1, v + r); ++k) {
        const std::uint64_t* src = &rows[static_cast<std::size_t>(k) * nw];
        for (int j = 0; j < nw; ++j)
          acc[j] |= src[j];
      }
      std::uint8_t* dst = &out[static_cast<std::size_t>(v) * w];
      for (int j = 0; j < nw; ++j)
        unpackBits(acc[j], dst + 64 * j, std::min(64, w - 64 * j));
    }
  });
}

namespace {

// One row's window sums (see boxSmooth): padded holds w + 2r floats, zero outside
// [r, w + r) on entry and after; acc w doubles. Radius 2 (the default) in one pass, in
// registers: the same exact sums, so the same floats.
EDGEGRASP_ROW_KERNEL void
boxRowSums(const float* __restrict z, const std::uint8_t* __restrict valid,
           float* __restrict padded, double* __restrict acc, float* __restrict out,
           int w, int r)
{
  for (int u = 0; u < w; ++u)
    padded[u + r] = valid[u] ? z[u] : 0.0f;
  if (r == 2) {
    const float* p = padded;
    for (int u = 0; u < w; ++u)
      out[u] = static_cast<float>(
          (((static_cast<double>(p[u]) + static_cast<double>(p[u + 1])) +
            static_cast<double>(p[u + 2])) +
           static_cast<double>(p[u + 3])) +
          static_cast<double>(p[u + 4]));
    return;
  }
  for (int u = 0; u < w; ++u)
    acc[u] = padded[u];
  for (int k = 1; k <= 2 * r; ++k) {
    const float* in = padded + k;
    for (int u = 0; u < w; ++u)
      acc[u] += in[u];
  }
  for (int u = 0; u < w; ++u)
    out[u] = static_cast<float>(acc[u]);
}

// dst = norm · (the sum of `rows` consecutive rows from src, added in order, from 0).
// The row sums are never −0 (sums of depths and zeros), so 0 + the first row is the
// first row itself. Five rows (radius 2, the default) in one pass, in registers.
EDGEGRASP_ROW_KERNEL void
boxColumnSums(const float* __restrict src, int rows, float* __restrict dst, int w,
              float norm)
{
  const std::size_t wz = static_cast<std::size_t>(w);
  if (rows == 5) {
    const float *r0 = src, *r1 = src + wz, *r2 = src + 2 * wz, *r3 = src + 3 * wz,
                *r4 = src + 4 * wz;
    for (int u = 0; u < w; ++u)
      dst[u] = ((((r0[u] + r1[u]) + r2[u]) + r3[u]) + r4[u]) * norm;
    return;
  }
  for (int u = 0; u < w; ++u)
    dst[u] = 0.0f;
  for (int k = 0; k < rows; ++k) {
    const float* in = src + static_cast<std::size_t>(k) * w;
    for (int u = 0; u < w; ++u)
      dst[u] += in[u];
  }
  for (int u = 0; u < w; ++u)
    dst[u] *= norm;
}

} // namespace

void
boxSmooth(const std::vector<float>& z, const std::vector<std::uint8_t>& valid, int w,
          int h, int r, std::vector<float>& out, Workspace& ws, const Bands& bands,
          const std::function<void(int, int)>& rows_done)
{
  out.resize(z.size());
  if (r <= 0) {
    out = z;
    if (rows_done)
      forEachBand(h, bands, [&](int v0, int v1, int) { rows_done(v0, v1); });
    return;
  }
  std::vector<float>& tmp = ws.tmpf;
  tmp.resize(z.size());
  const float norm = 1.0f / static_cast<float>((2 * r + 1) * (2 * r + 1));
  // Rows: each window's sum in double, term by term over a zero-padded copy of the row
  // (vectorizes; a running sum would be one long dependency chain). Valid depths lie
  // in [min_depth_m, max_depth_m], whose ratio EdgeParams::validate() keeps under 1e6:
  // every float there is a multiple of ulp(min) >= min·2^-24, and 2r+2 <= 42 of them
  // (r <= 20) add up to less than 42e6·2^24 < 2^53 such units, so every partial sum is
  // exact in double, in any order (the running sum of earlier builds gave the same
  // doubles, hence the same floats).
  forEachBand(h, bands, [&, w, r](int v0, int v1, int) {
    std::vector<float> padded(static_cast<std::size_t>(w + 2 * r), 0.0f);
    std::vector<double> acc(static_cast<std::size_t>(w));
    for (int v = v0; v < v1; ++v) {
      const std::size_t row = static_cast<std::size_t>(v) * w;
      boxRowSums(z.data() + row, valid.data() + row, padded.data(), acc.data(),
                 tmp.data() + row, w, r);
    }
  });
  // Columns: direct sums of the 2r+1 row sums, walked row by row (cache friendly;
  // running float sums would drift over 480 rows).
  forEachBand(h, bands, [&, w, h, r, norm](int v0, int v1, int) {
    for (int v = v0; v < v1; ++v) {
      const int k0 = std::max(0, v - r), k1 = std::min(h - 1, v + r);
      boxColumnSums(tmp.data() + static_cast<std::size_t>(k0) * w, k1 - k0 + 1,
                    out.data() + static_cast<std::size_t>(v) * w, w, norm);
    }
    if (rows_done)
      rows_done(v0, v1);
  });
}

} // namespace detail
} // namespace filters
} // namespace edgegrasp
