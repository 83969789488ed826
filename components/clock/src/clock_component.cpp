// The `clock` component: the experiment's simulated clock (LockstepClock) on DDS. Runs in its
// own container on the team domain and opens one more participant per robot domain
// (ClockParams::domains); publishes each tick on all of them (rt/rendezvous/clock) and reads
// the consumers' acknowledgements (rt/rendezvous/clock_ack). Ticks come no faster than
// `speedup` simulated seconds per wall second (0: as fast as the acknowledgements allow).
#include <rendezvous/msg/clockPubSubTypes.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>

#include "rendezvous/clock/lockstep.h"
#include "rendezvous/dds/endpoints.h"
#include "rendezvous/dds/participant.h"
#include "rendezvous/dds/topics.h"
#include "rendezvous/interfaces/component.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/json.h"

namespace rendezvous::clock {

using ClockType = msg::dds_::Clock_PubSubType;
using AckType = msg::dds_::ClockAck_PubSubType;
using WallClock = std::chrono::steady_clock;

namespace {

class ClockComponent : public Component {
 public:
  std::string out_dir;
  ClockParams params;
  LockstepClock lockstep;
  std::function<void()> wake;
  std::vector<std::unique_ptr<dds::Participant>> domains;  // the robots' domains
  std::vector<std::unique_ptr<dds::Writer<ClockType>>> writers;
  std::vector<std::unique_ptr<dds::Reader<AckType>>> readers;
  std::mutex mutex;
  std::deque<msg::dds_::ClockAck_> acks;
  WallClock::time_point start = WallClock::now();
  WallClock::time_point first_tick, tick_issued = WallClock::now();
  WallClock::time_point last_publish;
  double slowest_tick_s = 0.0;
  bool started = false;
  std::string failure;

  explicit ClockComponent(const ComponentOptions& o)
      : out_dir(o.output_dir),
        params(ClockParams::FromParams(o.params)),
        lockstep(params),
        wake(o.wake) {
    Attach(*o.participant);
    for (uint32_t d : params.domains) {
      if (d == o.participant->domain_id()) continue;
      dds::ParticipantOptions po;
      po.domain_id = d;
      po.name = "rendezvous_clock";
      po.partitions = o.participant->partitions();
      po.security = o.participant->security();
      domains.push_back(std::make_unique<dds::Participant>(po));
      Attach(*domains.back());
    }
  }

  void Attach(const dds::Participant& p) {
    writers.push_back(std::make_unique<dds::Writer<ClockType>>(p, dds::kClockTopic));
    readers.push_back(std::make_unique<dds::Reader<AckType>>(
        p, dds::kClockAckTopic, [this](const msg::dds_::ClockAck_& a) {
          {
            std::lock_guard<std::mutex> lock(mutex);
            acks.push_back(a);
          }
          if (wake) wake();
        }));
  }

  void TakeAcks() {
    std::deque<msg::dds_::ClockAck_> in;
    {
      std::lock_guard<std::mutex> lock(mutex);
      in.swap(acks);
    }
    for (const auto& a : in) {
      const std::string who = ConsumerName(a.robot_id(), a.component_name());
      if (a.hello()) {
        lockstep.Hello(who, a.phase_mask());
      } else if (a.phase() < kNumPhases) {
        lockstep.Ack(who, a.step(), static_cast<ClockPhase>(a.phase()), a.busy());
      }
    }
  }

  void Publish(const Tick& t) {
    msg::dds_::Clock_ s;
    s.stamp_ns(t.stamp_ns);
    s.step(t.step);
    s.phase(static_cast<uint8_t>(t.phase));
    s.last_step(t.last_step);
    s.main_tick(t.main);
    s.step_ns(t.step_ns);
    last_publish = WallClock::now();
    for (auto& w : writers) {
      if (!w->Write(s)) throw Error("clock: DDS refused tick " + std::to_string(t.step));
    }
  }

  void Spin() override {
    TakeAcks();
    const auto now = WallClock::now();
    while (lockstep.ReadyToAdvance()) {
      const auto next_step =
          lockstep.current()
              ? lockstep.current()->step + (lockstep.current()->phase == ClockPhase::kSend)
              : 0;
      if (!started) {
        started = true;
        first_tick = now;
        std::fprintf(stderr,
                     "[clock] every consumer ready after %.1f s: %zu consumers, ticks of %.3f s to "
                     "t = %.1f s\n",
                     std::chrono::duration<double>(now - start).count(), params.consumers.size(),
                     params.step_s, params.end_s);
      }
      if (params.speedup > 0) {
        // Never ahead of wall time scaled by speedup (ticks of one step share its due time).
        const double due = static_cast<double>(next_step) * static_cast<double>(params.step_ns()) *
                           1e-9 / params.speedup;
        if (std::chrono::duration<double>(now - first_tick).count() < due) return;
      }
      slowest_tick_s =
          std::max(slowest_tick_s, std::chrono::duration<double>(now - tick_issued).count());
      const Tick t = lockstep.Advance();
      tick_issued = now;
      Publish(t);
    }
    const double waited = std::chrono::duration<double>(now - tick_issued).count();
    // The current tick again now and then: a follower whose reader matched after it was
    // written does not always get it (transient-local or not, inside one process).
    if (lockstep.current() && !lockstep.Finished() &&
        now - last_publish > std::chrono::milliseconds(200)) {
      Publish(*lockstep.current());
    }
    if (!lockstep.Finished() && waited > params.timeout_s) {
      std::string who;
      for (const auto& w : lockstep.Waiting()) who += (who.empty() ? "" : ", ") + w;
      throw Error("clock: waited " + std::to_string(static_cast<int>(waited)) + " s for " + who +
                  (lockstep.current() ? " at t = " + std::to_string(lockstep.current()->t_s()) +
                                            " s (" + ToString(lockstep.current()->phase) + ")"
                                      : std::string(" to start")));
    }
  }

  void WriteResult() {
    Json r;
    r["step_s"] = params.step_s;
    r["end_s"] = params.end_s;
    r["speedup"] = params.speedup;
    r["finished"] = lockstep.Finished();
    r["last_t_s"] = lockstep.current() ? lockstep.current()->t_s() : 0.0;
    r["ticks_wall_s"] =
        started ? std::chrono::duration<double>(WallClock::now() - first_tick).count() : 0.0;
    r["slowest_tick_wall_s"] = slowest_tick_s;
    r["unexpected_acks"] = lockstep.unexpected();
    WriteJsonFile(r, out_dir + "/clock.json");
  }

  bool Done() const override { return lockstep.Finished(); }

  std::string Status() const override {
    char line[256];
    const auto& c = lockstep.current();
    std::string waiting;
    for (const auto& w : lockstep.Waiting()) waiting += (waiting.empty() ? "" : ",") + w;
    std::snprintf(line, sizeof(line), "clock: t = %.2f s of %.1f (%s), waiting for %s",
                  c ? c->t_s() : 0.0, params.end_s, c ? ToString(c->phase) : "not started",
                  waiting.empty() ? "nobody" : waiting.c_str());
    return line;
  }

  void Shutdown() override { WriteResult(); }
};

}  // namespace

}  // namespace rendezvous::clock

RENDEZVOUS_REGISTER_COMPONENT(rendezvous::clock::ClockComponent, "clock")
