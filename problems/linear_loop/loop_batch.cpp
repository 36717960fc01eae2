// The sampled loop's lane kernel (docs/lti.md, "Batches in lanes"): W responses in lockstep SIMD
// lanes (problems/closed_loop/lockstep.hpp), each lane its own controller and set-point / load
// step, running loop_step.hpp's functions as the scalar responses do, so every lane has the bits
// of SampledLoop::setpoint() / load(). A lane whose response diverges ends at once and takes the
// next job; the lanes then sit at different time indices (per-lane time, window and delay line).
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "problems/closed_loop/lockstep.hpp"
#include "problems/linear_loop/loop.hpp"
#include "problems/linear_loop/loop_step.hpp"

namespace gaintune::linear_loop {
namespace {

using closed_loop::LaneBits;
using closed_loop::MaskOf;

template <int W, std::size_t N>
class LoopKernel {
 public:
  static constexpr int width = W;
  using T = closed_loop::LaneNumber<W>;

  LoopKernel(const SampledPlant& plant, const closed_loop::TimeGrid& grid, const LoopShape& shape,
             std::span<const SampledLoop::Job> jobs, std::span<SampledLoop::Result> out, std::span<unsigned char> done, double band)
      : p_(plant), g_(grid), shape_(shape), jobs_(jobs), out_(out), done_(done), band_(band),
        acc_{closed_loop::BasicErrorAccumulator<T>(grid.second_half_start(), 0.02),
             closed_loop::BasicInputAccumulator<T, 1>(grid.second_half_start(), {0.0}), closed_loop::BasicStepAccumulator<T>(T(1.0), band)},
        line_(static_cast<std::size_t>(W) * std::max<std::size_t>(plant.delay, 1), 0.0) {}

  bool start(int lane, std::size_t i) {
    using closed_loop::set_lane;
    const SampledLoop::Job& job = jobs_[i];
    job_[lane] = i, k_[lane] = 0, head_[lane] = 0, diverged_[lane] = false;
    set_gains(gains_, lane, *job.controller, g_.dt());
    for (std::size_t j = 0; j < N; ++j) set_lane(s_.x[j], lane, 0.0);
    for (std::size_t j = 0; j < 2; ++j) set_lane(s_.xc[j], lane, 0.0);
    set_lane(s_.integral, lane, 0.0), set_lane(s_.deriv, lane, 0.0), set_lane(s_.y_prev, lane, 0.0), set_lane(s_.u_prev, lane, 0.0);
    const LoopAccumulators<double> fresh = fresh_accumulators(g_.second_half_start(), job.r, job.target, band_);
    acc_.err.set_lane(lane, fresh.err), acc_.inp.set_lane(lane, fresh.inp), acc_.step.set_lane(lane, fresh.step);
    set_lane(r_, lane, job.r), set_lane(dist_, lane, job.dist);
    std::fill_n(line_.begin() + static_cast<long>(static_cast<std::size_t>(lane) * p_.delay), p_.delay, 0.0);
    out_[i] = SampledLoop::Result{};
    return true;
  }

  LaneBits step(LaneBits busy) {
    using closed_loop::lane;
    using closed_loop::set_lane;
    const double h = g_.dt();
    const std::size_t window = g_.second_half_start(), delay = p_.delay;
    // The lanes' time and sample position: one value for all when they are at one index.
    T t;
    closed_loop::SamplePosition<T> pos;
    MaskOf<T> first;
    const closed_loop::CommonIndex at = closed_loop::common_index(k_, busy);
    if (at.aligned) {
      const closed_loop::SamplePosition<double> p = closed_loop::sample_position(at.k, window);
      t = T(g_.time(at.k));
      pos = {closed_loop::uniform_mask<T>(p.has_prev), closed_loop::uniform_mask<T>(p.in_window),
             closed_loop::uniform_mask<T>(p.pair_in_window)};
      first = closed_loop::uniform_mask<T>(at.k == 0);
    } else {
      for (int l = 0; l < W; ++l) {
        const std::size_t k = k_[l];
        const closed_loop::SamplePosition<double> p = closed_loop::sample_position(k, window);
        set_lane(t, l, g_.time(k));
        set_lane(pos.has_prev, l, p.has_prev), set_lane(pos.in_window, l, p.in_window), set_lane(pos.pair_in_window, l, p.pair_in_window);
        set_lane(first, l, k == 0);
      }
    }
    T v_old = 0.0;
    if (delay)
      for (int l = 0; l < W; ++l) set_lane(v_old, l, line_[static_cast<std::size_t>(l) * delay + head_[l]]);
    const T y = delay == 0 && p_.d != 0.0
                    ? feedthrough_output<T, N>(shape_, gains_, s_, p_.d, r_, plant_output<T, N>(p_, s_, dist_), first, h)
                    : plant_output<T, N>(p_, s_, v_old);
    // Divergence (or NaN) ends a lane's run before this sample enters its metrics, as in the
    // scalar loop: its results are taken now.
    LaneBits ended = busy & ~closed_loop::bits(closed_loop::abs_of(y) <= 1e6);
    for (int l = 0; l < W; ++l) {
      if (!(ended >> l & 1u)) continue;
      SampledLoop::Result& res = out_[job_[l]];
      res.diverged = true, res.t_fail = lane(t, l);
      res.error = acc_.err.lane(l).finish(h, true);
      res.input = acc_.inp.lane(l).finish(h);
      res.step = acc_.step.lane(l).finish(h, true);
      diverged_[l] = true;
    }
    const T e = r_ - y;
    const T u = control<T, N>(shape_, gains_, s_, r_, y, e, first, h);
    acc_.err.add(pos, t, closed_loop::abs_of(e));
    acc_.inp.add(pos, {u});
    acc_.step.add(t, y);
    T v = u + dist_;  // the load enters at the process input
    if (delay) {
      for (int l = 0; l < W; ++l) {
        double& slot = line_[static_cast<std::size_t>(l) * delay + head_[l]];
        const double now = slot;
        slot = lane(v, l);
        set_lane(v, l, now);
        head_[l] = head_[l] + 1 == delay ? 0 : head_[l] + 1;
      }
    }
    plant_advance<T, N>(p_, s_, v);
    for (int l = 0; l < W; ++l) {
      if (!(busy >> l & 1u) || (ended >> l & 1u)) continue;
      if (++k_[l] > g_.steps()) ended |= 1u << l;
    }
    return ended;
  }

  void finish(int lane) {
    const std::size_t i = job_[lane];
    if (!diverged_[lane]) {
      const double h = g_.dt();
      out_[i].error = acc_.err.lane(lane).finish(h, false);
      out_[i].input = acc_.inp.lane(lane).finish(h);
      out_[i].step = acc_.step.lane(lane).finish(h, false);
    }
    done_[i] = 1;
  }

 private:
  const SampledPlant& p_;
  const closed_loop::TimeGrid& g_;
  LoopShape shape_;
  std::span<const SampledLoop::Job> jobs_;
  std::span<SampledLoop::Result> out_;
  std::span<unsigned char> done_;
  double band_;
  LoopGains<T> gains_;
  LoopState<T> s_;
  LoopAccumulators<T> acc_;
  T r_ = 0.0, dist_ = 0.0;
  std::vector<double> line_;  // lane l's delay line at [l delay, (l + 1) delay)
  std::array<std::size_t, W> job_{}, k_{}, head_{};
  std::array<bool, W> diverged_{};
};

template <std::size_t N>
void run_lanes(const SampledPlant& plant, const closed_loop::TimeGrid& grid, const LoopShape& shape,
                std::span<const SampledLoop::Job> jobs, std::span<SampledLoop::Result> out, std::span<unsigned char> done,
                const BatchControl& control, closed_loop::SimdPath path, double band) {
  closed_loop::lockstep_batch(path, jobs.size(), control,
                              [&]<int W>() { return LoopKernel<W, N>(plant, grid, shape, jobs, out, done, band); });
}

}  // namespace

void SampledLoop::run_batch(std::span<const Job> jobs, std::span<Result> out, std::span<unsigned char> done, const BatchControl& control,
                            closed_loop::SimdPath path, double band) const {
  if (out.size() < jobs.size() || done.size() < jobs.size()) throw std::logic_error("SampledLoop::run_batch: result spans too small");
  std::fill_n(done.begin(), jobs.size(), static_cast<unsigned char>(0));
  if (jobs.empty()) return;
  const LoopShape shape = shape_of(*jobs[0].controller);
  for (const Job& j : jobs)
    if (!(shape_of(*j.controller) == shape)) throw std::logic_error("SampledLoop::run_batch: controllers of different forms");
  switch (p_.n) {
    case 1: return run_lanes<1>(p_, *grid_, shape, jobs, out, done, control, path, band);
    case 2: return run_lanes<2>(p_, *grid_, shape, jobs, out, done, control, path, band);
    case 3: return run_lanes<3>(p_, *grid_, shape, jobs, out, done, control, path, band);
    case 4: return run_lanes<4>(p_, *grid_, shape, jobs, out, done, control, path, band);
    case 5: return run_lanes<5>(p_, *grid_, shape, jobs, out, done, control, path, band);
    case 6: return run_lanes<6>(p_, *grid_, shape, jobs, out, done, control, path, band);
    case 7: return run_lanes<7>(p_, *grid_, shape, jobs, out, done, control, path, band);
    default: return run_lanes<8>(p_, *grid_, shape, jobs, out, done, control, path, band);
  }
}

}  // namespace gaintune::linear_loop
