/* flock-cyclone-peer: a second DDS vendor (Eclipse Cyclone DDS, C API) in a running flock swarm.
 * Its types come from idl/flock_msgs.idl through Cyclone's idlc (plain names), or, built with
 * FLOCK_ROS2_NAMES, from the .msg files of ros2/flock_msgs through tests/interop/msg_to_dds_idl.py (the
 * types a ROS 2 RMW puts on the wire: flock_msgs::msg::dds_::UavState_, keyless). It
 *   1. reads `state`, `pose` and `metrics` until every vehicle 1..N has sent --min-samples states
 *      and poses and the monitor --min-metrics metrics of all N vehicles, checking each sample against the IDL's
 *      contract (ids 1..N, leader = id 1, enums in range, unit quaternions, stamps near this
 *      host's wall clock, 0 < d_min <= d_avg <= d_max, 2 <= vehicles <= N) and each state's position
 *      against the pose of that vehicle stamped nearest to it;
 *   2. with --hold-id K: writes MISSION_HOLD to vehicle K and waits until K's state shows HOLD
 *      (reason OPERATOR) while no other vehicle does, then MISSION_START to K and waits until K
 *      flies (FLOCKING) again.
 * Prints "ok: ..." / "FAIL: ..." lines and one JSON line of counts and latencies; exits 0 only if
 * every check passed. The Cyclone configuration (interfaces, discovery) comes from CYCLONEDDS_URI.
 *
 *   flock-cyclone-peer --domain D --swarm S --vehicles N [--hold-id K] [--timeout-s T]
 *                      [--min-samples M] [--min-metrics M]
 * Plain names: topics "state", "pose", "metrics", "mission_command" in partition S. ROS 2 names:
 * topics "rt/S/state", ... in no partition. */
#include <dds/dds.h>

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef FLOCK_ROS2_NAMES
#include "flock_msgs_ros2.h"
#define T(name) flock_msgs_msg_dds__##name##_
#define DESC(name) flock_msgs_msg_dds__##name##__desc
#define K_ROLE(x) flock_msgs_msg_UavState_Constants_ROLE_##x
#define K_MODE(x) flock_msgs_msg_UavState_Constants_MODE_##x
#define K_REASON(x) flock_msgs_msg_UavState_Constants_REASON_##x
#define K_MISSION(x) flock_msgs_msg_MissionCommand_Constants_MISSION_##x
#define NAMES "ros2"
#else
#include "flock_msgs.h"
#define T(name) flock_msg_##name
#define DESC(name) flock_msg_##name##_desc
#define K_ROLE(x) flock_msg_ROLE_##x
#define K_MODE(x) flock_msg_MODE_##x
#define K_REASON(x) flock_msg_REASON_##x
#define K_MISSION(x) flock_msg_MISSION_##x
#define NAMES "plain"
#endif

#define MAX_VEHICLES 64
#define MAX_SAMPLES 64
/* A pose and a state of one vehicle stamped this close are compared (the state's position is
 * the agent's reading of that pose); the vehicles fly at most 0.35 m/s (v_max of the presets),
 * so in 0.1 s they move 0.035 m, and the tolerance also covers the pose filter of the agent. */
#define PAIR_STAMP_S 0.1
#define PAIR_TOLERANCE_M 0.25
/* Stamps are wall-clock ns of the nodes on this host: within this of our own clock. */
#define STAMP_TOLERANCE_S 2.0

static int failures = 0;

static void fail(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (failures < 20) {
    fputs("FAIL: ", stdout);
    vfprintf(stdout, fmt, ap);
    fputc('\n', stdout);
  }
  va_end(ap);
  ++failures;
}

static void ok(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("ok:   ", stdout);
  vfprintf(stdout, fmt, ap);
  fputc('\n', stdout);
  va_end(ap);
  fflush(stdout);
}

static double now_s(void) { return (double)dds_time() * 1e-9; }

static bool finite3(const T(Vector3) * v) { return isfinite(v->x) && isfinite(v->y) && isfinite(v->z); }

static double dist3(const T(Vector3) * a, const T(Vector3) * b) {
  return sqrt((a->x - b->x) * (a->x - b->x) + (a->y - b->y) * (a->y - b->y) + (a->z - b->z) * (a->z - b->z));
}

struct vehicle {
  long states, poses, pairs;
  T(Vector3) pose_m;
  double pose_stamp_s;
  bool have_pose;
  unsigned mode, reason;
};

struct options {
  int domain, vehicles, hold_id, min_samples, min_metrics;
  double timeout_s;
  const char* swarm;
};

static struct vehicle fleet[MAX_VEHICLES + 1];
static long metrics_seen = 0;
static double last_metrics_t_s = -1.0;

static bool stamp_near(long long stamp_ns, const char* what, unsigned id) {
  const double age_s = now_s() - (double)stamp_ns * 1e-9;
  if (fabs(age_s) > STAMP_TOLERANCE_S) {
    fail("%s of vehicle %u stamped %.3f s from this host's clock (limit %.1f s)", what, id, age_s, STAMP_TOLERANCE_S);
    return false;
  }
  return true;
}

static void check_state(const T(UavState) * s, int n) {
  if (s->id < 1 || s->id > (unsigned)n) {
    fail("state with id %u: the swarm has vehicles 1..%d", s->id, n);
    return;
  }
  struct vehicle* v = &fleet[s->id];
  const unsigned role = (unsigned)s->role, mode = (unsigned)s->mode, reason = (unsigned)s->reason;
  const unsigned want_role = s->id == 1 ? (unsigned)K_ROLE(LEADER) : (unsigned)K_ROLE(FOLLOWER);
  if (role != want_role) fail("state of vehicle %u: role %u, expected %u (vehicle 1 leads)", s->id, role, want_role);
  if (mode > (unsigned)K_MODE(EMERGENCY)) fail("state of vehicle %u: mode %u outside the IDL enum", s->id, mode);
  if (reason > (unsigned)K_REASON(LINK_DEGRADED)) fail("state of vehicle %u: reason %u outside the IDL enum", s->id, reason);
  stamp_near(s->stamp_ns, "state", s->id);
  if (!finite3(&s->position_enu_m) || !finite3(&s->velocity_enu_mps) || !finite3(&s->last_input_enu_mps2))
    fail("state of vehicle %u: a vector is not finite", s->id);
  if (s->neighbour_ids._length > 32) fail("state of vehicle %u: %u neighbours (bound 32)", s->id, s->neighbour_ids._length);
  for (uint32_t i = 0; i < s->neighbour_ids._length && i < 32; ++i) {
    const uint32_t nb = s->neighbour_ids._buffer[i];
    if (nb < 1 || nb > (uint32_t)n || nb == s->id) fail("state of vehicle %u: neighbour id %u", s->id, nb);
  }
  if (v->have_pose && fabs((double)s->stamp_ns * 1e-9 - v->pose_stamp_s) <= PAIR_STAMP_S) {
    const double d = dist3(&s->position_enu_m, &v->pose_m);
    if (d > PAIR_TOLERANCE_M)
      fail("state of vehicle %u at (%.3f, %.3f, %.3f) is %.3f m from its pose (%.3f, %.3f, %.3f)", s->id,
           s->position_enu_m.x, s->position_enu_m.y, s->position_enu_m.z, d, v->pose_m.x, v->pose_m.y, v->pose_m.z);
    ++v->pairs;
  }
  v->mode = mode;
  v->reason = reason;
  ++v->states;
}

static void check_pose(const T(MocapPose) * p, int n) {
  if (p->id < 1 || p->id > (unsigned)n) {
    fail("pose with id %u: the swarm has vehicles 1..%d", p->id, n);
    return;
  }
  struct vehicle* v = &fleet[p->id];
  stamp_near(p->stamp_ns, "pose", p->id);
  const double qn = sqrt(p->orientation.x * p->orientation.x + p->orientation.y * p->orientation.y +
                         p->orientation.z * p->orientation.z + p->orientation.w * p->orientation.w);
  if (!(fabs(qn - 1.0) < 1e-6)) fail("pose of vehicle %u: |q| = %.9f, not a unit quaternion", p->id, qn);
  if (!p->tracking_valid) fail("pose of vehicle %u from the sim: tracking_valid false", p->id);
  /* The IDL: a source that knows the velocity (the sim) fills it. */
  if (!p->velocity_valid || !finite3(&p->velocity_enu_mps)) fail("pose of vehicle %u from the sim: no valid velocity", p->id);
  if (!finite3(&p->position_enu_m)) fail("pose of vehicle %u: position not finite", p->id);
  v->pose_m = p->position_enu_m;
  v->pose_stamp_s = (double)p->stamp_ns * 1e-9;
  v->have_pose = true;
  ++v->poses;
}

static void check_metrics(const T(SwarmMetrics) * m, int n) {
  stamp_near(m->stamp_ns, "metrics", 0);
  if (m->vehicles > (uint32_t)n || m->vehicles < 2) fail("metrics: vehicles %u, the swarm has %d", m->vehicles, n);
  if (!(m->t_s >= 0.0) || m->t_s < last_metrics_t_s) fail("metrics: t_s %.3f after %.3f", m->t_s, last_metrics_t_s);
  if (!(m->order >= 0.0 && m->order <= 1.0 + 1e-9)) fail("metrics: order %.4f outside [0, 1]", m->order);
  if (!(m->d_min_m > 0.0 && m->d_min_m <= m->d_avg_m + 1e-9 && m->d_avg_m <= m->d_max_m + 1e-9))
    fail("metrics: d_min %.3f, d_avg %.3f, d_max %.3f m are not 0 < d_min <= d_avg <= d_max", m->d_min_m, m->d_avg_m,
         m->d_max_m);
  if (!(m->effort_mps2 >= 0.0) || !isfinite(m->effort_mps2)) fail("metrics: effort %.4f m/s^2", m->effort_mps2);
  last_metrics_t_s = m->t_s;
  if (m->vehicles == (uint32_t)n) ++metrics_seen; /* counted once the monitor sees every vehicle */
}

#define TAKE_ALL(reader, type, check)                                              \
  do {                                                                             \
    void* buf[MAX_SAMPLES] = {NULL};                                               \
    dds_sample_info_t info[MAX_SAMPLES];                                           \
    int got;                                                                       \
    while ((got = dds_take((reader), buf, info, MAX_SAMPLES, MAX_SAMPLES)) > 0) {  \
      for (int k = 0; k < got; ++k)                                                \
        if (info[k].valid_data) check((const type*)buf[k], opt->vehicles);         \
      dds_return_loan((reader), buf, got);                                         \
      memset(buf, 0, sizeof buf);                                                  \
    }                                                                              \
  } while (0)

struct peer {
  dds_entity_t participant, state_r, pose_r, metrics_r, mission_w;
  uint32_t seq;
};

static void poll_once(struct peer* p, const struct options* opt) {
  TAKE_ALL(p->pose_r, T(MocapPose), check_pose);
  TAKE_ALL(p->state_r, T(UavState), check_state);
  TAKE_ALL(p->metrics_r, T(SwarmMetrics), check_metrics);
}

static bool all_read(const struct options* opt) {
  if (metrics_seen < opt->min_metrics) return false;
  for (int id = 1; id <= opt->vehicles; ++id)
    if (fleet[id].states < opt->min_samples || fleet[id].poses < opt->min_samples || fleet[id].pairs < 1) return false;
  return true;
}

static void topic_name(char* out, size_t size, const char* swarm, const char* topic) {
#ifdef FLOCK_ROS2_NAMES
  snprintf(out, size, "rt/%s/%s", swarm, topic);
#else
  (void)swarm;
  snprintf(out, size, "%s", topic);
#endif
}

static dds_entity_t must(dds_entity_t e, const char* what) {
  if (e < 0) {
    fprintf(stdout, "FAIL: cannot create %s: %s\n", what, dds_strretcode(e));
    exit(1);
  }
  return e;
}

static void create_entities(struct peer* p, const struct options* opt) {
  p->participant = must(dds_create_participant((dds_domainid_t)opt->domain, NULL, NULL), "the participant");
  dds_qos_t* group = dds_create_qos();
#ifndef FLOCK_ROS2_NAMES
  dds_qset_partition1(group, opt->swarm); /* plain names: the swarm is the partition */
#endif
  dds_entity_t sub = must(dds_create_subscriber(p->participant, group, NULL), "the subscriber");
  dds_entity_t pub = must(dds_create_publisher(p->participant, group, NULL), "the publisher");
  dds_delete_qos(group);

  /* docs/interop.md: state, pose and metrics are BEST_EFFORT, VOLATILE; a deeper history than
   * the swarm's KEEP_LAST 1 so that nothing is lost between two takes. */
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(rq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 32);
  char name[256];
  topic_name(name, sizeof name, opt->swarm, "state");
  p->state_r = must(dds_create_reader(sub, must(dds_create_topic(p->participant, &DESC(UavState), name, NULL, NULL), name), rq, NULL), "the state reader");
  topic_name(name, sizeof name, opt->swarm, "pose");
  p->pose_r = must(dds_create_reader(sub, must(dds_create_topic(p->participant, &DESC(MocapPose), name, NULL, NULL), name), rq, NULL), "the pose reader");
  topic_name(name, sizeof name, opt->swarm, "metrics");
  p->metrics_r = must(dds_create_reader(sub, must(dds_create_topic(p->participant, &DESC(SwarmMetrics), name, NULL, NULL), name), rq, NULL), "the metrics reader");
  dds_delete_qos(rq);

  /* mission_command: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 4 (the swarm's readers ask for
   * transient-local, so a volatile writer would not match). */
  dds_qos_t* wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(wq, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 4);
  topic_name(name, sizeof name, opt->swarm, "mission_command");
  p->mission_w = must(dds_create_writer(pub, must(dds_create_topic(p->participant, &DESC(MissionCommand), name, NULL, NULL), name), wq, NULL), "the mission_command writer");
  dds_delete_qos(wq);
}

static bool send_mission(struct peer* p, uint32_t target, unsigned kind) {
  T(MissionCommand) m;
  memset(&m, 0, sizeof m);
  m.target_id = target;
  m.kind = kind;
  m.stamp_ns = dds_time();
  m.seq = ++p->seq;
  const dds_return_t rc = dds_write(p->mission_w, &m);
  if (rc != DDS_RETCODE_OK) fail("dds_write(mission_command): %s", dds_strretcode(rc));
  return rc == DDS_RETCODE_OK;
}

/* Polls until vehicle `id` shows `mode` (and, if reason >= 0, that reason) or the deadline;
 * returns the latency in s from `t0_s`, or -1. `others_not_held`: fail if another vehicle shows
 * HOLD for the operator meanwhile (the mission was for `id` only). */
static double wait_for_mode(struct peer* p, const struct options* opt, int id, unsigned mode, int reason, double t0_s,
                            double deadline_s, bool others_not_held) {
  for (;;) {
    poll_once(p, opt);
    if (others_not_held) {
      for (int k = 1; k <= opt->vehicles; ++k)
        if (k != id && fleet[k].mode == (unsigned)K_MODE(HOLD) && fleet[k].reason == (unsigned)K_REASON(OPERATOR)) {
          fail("vehicle %d shows HOLD (operator) after a HOLD for vehicle %d only", k, id);
          return -1;
        }
    }
    if (fleet[id].mode == mode && (reason < 0 || fleet[id].reason == (unsigned)reason)) return now_s() - t0_s;
    if (now_s() > deadline_s) return -1;
    dds_sleepfor(DDS_MSECS(2));
  }
}

static int parse_int(const char* flag, const char* text, int lo, int hi) {
  char* end = NULL;
  const long v = strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < lo || v > hi) {
    fprintf(stderr, "flock-cyclone-peer: %s '%s' is not an integer in %d..%d\n", flag, text, lo, hi);
    exit(2);
  }
  return (int)v;
}

int main(int argc, char** argv) {
  struct options opt = {.domain = -1, .vehicles = 0, .hold_id = 0, .min_samples = 20, .min_metrics = 3, .timeout_s = 30.0, .swarm = NULL};
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (v == NULL) {
      fprintf(stderr, "flock-cyclone-peer: %s needs a value\n", a);
      return 2;
    }
    if (strcmp(a, "--domain") == 0) opt.domain = parse_int(a, v, 0, 232);
    else if (strcmp(a, "--swarm") == 0) opt.swarm = v;
    else if (strcmp(a, "--vehicles") == 0) opt.vehicles = parse_int(a, v, 2, MAX_VEHICLES);
    else if (strcmp(a, "--hold-id") == 0) opt.hold_id = parse_int(a, v, 0, MAX_VEHICLES);
    else if (strcmp(a, "--min-samples") == 0) opt.min_samples = parse_int(a, v, 1, 100000);
    else if (strcmp(a, "--min-metrics") == 0) opt.min_metrics = parse_int(a, v, 1, 100000);
    else if (strcmp(a, "--timeout-s") == 0) opt.timeout_s = parse_int(a, v, 1, 600);
    else {
      fprintf(stderr, "flock-cyclone-peer: unknown option '%s'\n", a);
      return 2;
    }
    ++i;
  }
  if (opt.domain < 0 || opt.swarm == NULL || opt.vehicles == 0) {
    fprintf(stderr, "usage: flock-cyclone-peer --domain D --swarm S --vehicles N [--hold-id K] [--timeout-s T] [--min-samples M] [--min-metrics M]\n");
    return 2;
  }
  if (opt.hold_id > opt.vehicles) {
    fprintf(stderr, "flock-cyclone-peer: --hold-id %d is not one of the %d vehicles\n", opt.hold_id, opt.vehicles);
    return 2;
  }

  struct peer p = {0};
  create_entities(&p, &opt);
  const double start_s = now_s();
  const double deadline_s = start_s + opt.timeout_s;
  while (!all_read(&opt) && now_s() < deadline_s && failures == 0) {
    poll_once(&p, &opt);
    dds_sleepfor(DDS_MSECS(5));
  }
  long states = 0, poses = 0, pairs = 0;
  for (int id = 1; id <= opt.vehicles; ++id) {
    states += fleet[id].states;
    poses += fleet[id].poses;
    pairs += fleet[id].pairs;
    if (fleet[id].states < opt.min_samples || fleet[id].poses < opt.min_samples || fleet[id].pairs < 1)
      fail("vehicle %d: %ld states, %ld poses, %ld state-pose pairs read in %.0f s (want %d, %d, 1)", id,
           fleet[id].states, fleet[id].poses, fleet[id].pairs, opt.timeout_s, opt.min_samples, opt.min_samples);
  }
  if (metrics_seen < opt.min_metrics)
    fail("%ld metrics samples counting all %d vehicles read (want %d)", metrics_seen, opt.vehicles, opt.min_metrics);
  if (failures == 0)
    ok("%s names: read %ld states, %ld poses (%ld state-pose pairs within %.2f m) of %d vehicles and %ld metrics in %.1f s",
       NAMES, states, poses, pairs, PAIR_TOLERANCE_M, opt.vehicles, metrics_seen, now_s() - start_s);

  double hold_s = -1, start_again_s = -1;
  if (failures == 0 && opt.hold_id > 0) {
    const int k = opt.hold_id;
    /* Every vehicle's agent and the sim read missions: wait for them to match our writer. */
    dds_publication_matched_status_t st;
    do {
      poll_once(&p, &opt);
      dds_get_publication_matched_status(p.mission_w, &st);
      if ((int)st.current_count >= opt.vehicles) break;
      dds_sleepfor(DDS_MSECS(10));
    } while (now_s() < deadline_s);
    if ((int)st.current_count < opt.vehicles) {
      fail("mission_command writer matched %u reader(s), want at least %d (one per vehicle)", st.current_count, opt.vehicles);
    } else if (wait_for_mode(&p, &opt, k, (unsigned)K_MODE(FLOCKING), -1, now_s(), deadline_s, false) < 0) {
      fail("vehicle %d never showed FLOCKING before the HOLD (mode %u)", k, fleet[k].mode);
    } else {
      ok("mission_command writer matched %u readers", st.current_count);
      double t0 = now_s();
      if (send_mission(&p, (uint32_t)k, (unsigned)K_MISSION(HOLD))) {
        hold_s = wait_for_mode(&p, &opt, k, (unsigned)K_MODE(HOLD), (int)K_REASON(OPERATOR), t0, t0 + 5.0, true);
        if (hold_s < 0) fail("HOLD to vehicle %d: its state shows mode %u reason %u after 5 s, not HOLD (operator)", k, fleet[k].mode, fleet[k].reason);
        else ok("HOLD to vehicle %d obeyed in %.1f ms; no other vehicle held", k, hold_s * 1e3);
      }
      /* Stay held a moment: every other vehicle must stay out of an operator HOLD. */
      if (hold_s >= 0) {
        const double until_s = now_s() + 0.5;
        while (now_s() < until_s && failures == 0) {
          wait_for_mode(&p, &opt, k, (unsigned)K_MODE(HOLD), (int)K_REASON(OPERATOR), now_s(), now_s(), true);
          if (fleet[k].mode != (unsigned)K_MODE(HOLD)) fail("vehicle %d left HOLD by itself (mode %u)", k, fleet[k].mode);
          dds_sleepfor(DDS_MSECS(20));
        }
        t0 = now_s();
        if (failures == 0 && send_mission(&p, (uint32_t)k, (unsigned)K_MISSION(START))) {
          start_again_s = wait_for_mode(&p, &opt, k, (unsigned)K_MODE(FLOCKING), -1, t0, t0 + 5.0, false);
          if (start_again_s < 0) fail("START to vehicle %d: its state shows mode %u after 5 s, not FLOCKING", k, fleet[k].mode);
          else ok("START to vehicle %d obeyed in %.1f ms", k, start_again_s * 1e3);
        }
      }
    }
  }
  printf("{\"names\": \"%s\", \"vehicles\": %d, \"states\": %ld, \"poses\": %ld, \"pairs\": %ld, \"metrics\": %ld, "
         "\"hold_ms\": %.1f, \"start_ms\": %.1f, \"failures\": %d}\n",
         NAMES, opt.vehicles, states, poses, pairs, metrics_seen, hold_s * 1e3, start_again_s * 1e3, failures);
  dds_delete(p.participant);
  return failures == 0 ? 0 : 1;
}
