#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>

#include "mrqp/error.hpp"
#include "mrqp/run/summary.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using nlohmann::json;

json torquesJson(const std::vector<TorquePeak>& torques) {
  json out = json::array();
  for (const auto& t : torques)
    out.push_back({{"joint", t.joint}, {"peak_Nm", t.peak}, {"limit_Nm", t.limit}});
  return out;
}

json transitionsJson(const std::vector<TransitionRecord>& records) {
  json out = json::array();
  for (const TransitionRecord& t : records)
    out.push_back({{"time_s", t.time},
                   {"demo_time_s", t.demoTime},
                   {"event_id", t.eventId},
                   {"event", t.eventId >= 0 ? t.eventText() : std::string()},
                   {"kind", toString(t.kind)},
                   {"phase", toString(t.phase)},
                   {"pair", t.pair},
                   {"contact", t.contact},
                   {"event_time_s", t.eventTime},
                   {"reason", t.reason},
                   {"supports", t.supports},
                   {"subject", t.subject},
                   {"value", t.value},
                   {"unit", t.unit},
                   {"text", t.text}});
  return out;
}

// Goals, phases, the free excursion and the grasps' slip: what the demonstration did.
void addOutcomes(json& j, const RunSummary& s) {
  json goals = json::array();
  for (const auto& g : s.goals)
    goals.push_back({{"goal", g.text},
                     {"met", g.met},
                     {"value", g.value},
                     {"position", {g.position.x(), g.position.y(), g.position.z()}}});
  j["goals"] = goals;
  json phases = json::array();
  for (const auto& p : s.phases) {
    json links = json::object();
    for (const auto& [surface, e] : p.tracking)
      links[surface] = {{"rms_m", e.first}, {"max_m", e.second}};
    phases.push_back(
        {{"phase", p.name}, {"start_s", p.start}, {"end_s", p.end}, {"tracking", links}});
  }
  j["phases"] = phases;
  json ex = json::object();
  for (const auto& [surface, mm] : s.freeExcursionX)
    ex[surface] = {{"min_x_m", mm.first}, {"max_x_m", mm.second}};
  j["free_excursion_x"] = ex;
  json slips = json::object();
  for (const auto& [name, sl] : s.graspSlip)
    slips[name] = {{"max_translation_m", sl.translation},
                   {"max_rotation_rad", sl.rotation},
                   {"max_translation_time_s", sl.time}};
  j["grasp_slip"] = slips;
}

// The live stream's counts and the contact loads.
void addStreamsAndLoads(json& j, const RunSummary& s) {
  if (s.live) {
    const MocapStreamStats& m = s.liveStats;
    j["live_mocap"] = {{"received", m.received},
                       {"delivered", m.delivered},
                       {"duplicates", m.duplicates},
                       {"reordered", m.reordered},
                       {"late", m.late},
                       {"missing", m.missing},
                       {"malformed", m.malformed},
                       {"implausible", m.implausible},
                       {"wait_ticks", s.liveWaitTicks}};
  }
  json loads = json::object();
  for (const auto& [name, l] : s.contactLoads)
    loads[name] = {{"seconds", l.seconds},
                   {"planned_mean_N", l.plannedMean},
                   {"planned_max_N", l.plannedMax},
                   {"sim_mean_N", l.simMean},
                   {"sim_max_N", l.simMax},
                   {"held_seconds", l.heldSeconds},
                   {"planned_mean_held_N", l.plannedMeanHeld},
                   {"sim_mean_held_N", l.simMeanHeld},
                   {"error_mean_held_N", l.errorMeanHeld}};
  j["contact_loads"] = loads;
  json objects = json::object();
  for (const auto& [name, t] : s.objectTracking)
    objects[name] = {{"planned_seconds", t.seconds},
                     {"max_position_error_m", t.maxPositionError},
                     {"max_angle_error_rad", t.maxAngleError},
                     {"max_joint_error", t.maxJointError},
                     {"max_joint_error_time_s", t.maxJointErrorTime}};
  j["object_tracking"] = objects;
  json estimates = json::object();
  for (const auto& [name, e] : s.estimates) {
    json history = json::array();
    for (const auto& h : e.history)
      history.push_back(
          {{"t", h[0]}, {"mass_kg", h[1]}, {"mass_std_kg", h[2]}, {"com_m", {h[3], h[4], h[5]}}});
    const InertiaEstimate& f = e.final;
    const Eigen::Vector3d& com = f.inertia.com();
    estimates[name] = {{"mass_kg", f.inertia.mass()},
                       {"mass_std_kg", f.massStd},
                       {"com_m", {com.x(), com.y(), com.z()}},
                       {"com_std_m", {f.comStd.x(), f.comStd.y(), f.comStd.z()}},
                       {"inertia_estimated", f.inertiaEstimated},
                       {"samples", f.samples},
                       {"published", e.published},
                       {"believed_mass_kg", e.believedMassKg},
                       {"history", history}};
  }
  j["estimates"] = estimates;
}

}  // namespace

void writeSummary(const fs::path& file, const RunSummary& s) {
  json j;
  j["scenario"] = s.scenario;
  j["overrides"] = s.overrides;
  j["backend"] = s.backend;
  j["success"] = s.success;
  j["reason"] = s.reason;
  j["simulated_time_s"] = s.simulatedTime;
  j["wall_time_s"] = s.wallSeconds;
  j["base_height_start_m"] = s.baseHeightStart;
  j["base_height_end_m"] = s.baseHeightEnd;
  j["max_tilt_rad"] = s.maxTilt;
  j["max_base_deviation_m"] = s.maxBaseError;
  j["min_support_margin_m"] =
      std::isfinite(s.minSupportMargin) ? json(s.minSupportMargin) : json(nullptr);
  j["qp_failures"] = s.qpFailures;
  j["first_qp_failure"] = s.firstFailure;
  j["solve_time_s"] = {
      {"p50", s.solveP50}, {"p90", s.solveP90}, {"p99", s.solveP99}, {"max", s.solveMax}};
  j["tick_time_s"] = {{"p50", s.tickP50}, {"p99", s.tickP99}};
  json tr = json::array();
  for (const auto& t : s.tracking)
    tr.push_back({{"task", t.name}, {"rms", t.rms}, {"max", t.max}, {"final", t.final}});
  j["tracking"] = tr;
  j["peak_torques"] = torquesJson(s.torques);
  j["peak_torques_holding"] = torquesJson(s.torquesHolding);
  j["max_torque_step"] = {
      {"joint", s.maxTorqueStep.joint}, {"Nm", s.maxTorqueStep.nm}, {"t", s.maxTorqueStep.time}};
  addOutcomes(j, s);
  j["snapshots"] = s.snapshots;
  j["events"] = s.events;
  j["transitions"] = transitionsJson(s.transitions);
  j["demo_time_s"] = s.demoTime;
  addStreamsAndLoads(j, s);
  std::ofstream out(file);
  if (!out) throw DataError(fmt::format("{}: cannot write the summary", file.string()));
  out << j.dump(2) << "\n";
}

void printSummary(std::ostream& out, const RunSummary& s) {
  out << fmt::format("\n{}: {} ({})\n", s.scenario, s.success ? "SUCCESS" : "FAILURE", s.reason);
  out << fmt::format("  simulated {:.2f} s with {} in {:.1f} s of wall time\n", s.simulatedTime,
                     s.backend, s.wallSeconds);
  out << fmt::format(
      "  base height {:.3f} -> {:.3f} m, max tilt {:.1f} deg, max base deviation from the plan "
      "{:.1f} mm, "
      "min CoM support margin {:.1f} mm\n",
      s.baseHeightStart, s.baseHeightEnd, s.maxTilt * 180 / std::numbers::pi, 1000 * s.maxBaseError,
      std::isfinite(s.minSupportMargin) ? 1000 * s.minSupportMargin : 0.0);
  out << fmt::format(
      "  QP solve time p50 {:.0f} us, p90 {:.0f} us, p99 {:.0f} us, max {:.0f} us; {} failed "
      "ticks\n",
      1e6 * s.solveP50, 1e6 * s.solveP90, 1e6 * s.solveP99, 1e6 * s.solveMax, s.qpFailures);
  if (!s.tracking.empty()) {
    out << "  tracking (task: rms / max / final error):\n";
    for (const auto& t : s.tracking)
      out << fmt::format("    {:<24} {:.4f} / {:.4f} / {:.4f}\n", t.name, t.rms, t.max, t.final);
  }
  if (!s.maxTorqueStep.joint.empty())
    out << fmt::format(
        "  largest tick-to-tick step of a planned joint torque: {:.2f} N m ({} at t = "
        "{:.3f} s)\n",
        s.maxTorqueStep.nm, s.maxTorqueStep.joint, s.maxTorqueStep.time);
  out << "  peak torques against limits:\n";
  for (std::size_t i = 0; i < s.torques.size() && i < 6; ++i)
    out << fmt::format("    {:<14} {:7.2f} / {:6.1f} N m ({:.0f} %)\n", s.torques[i].joint,
                       s.torques[i].peak, s.torques[i].limit,
                       100 * s.torques[i].peak / s.torques[i].limit);
  if (!s.torquesHolding.empty() && s.torquesHolding[0].peak > 0) {
    out << "  peak torques while holding:\n";
    for (std::size_t i = 0; i < s.torquesHolding.size() && i < 6; ++i)
      out << fmt::format("    {:<14} {:7.2f} / {:6.1f} N m ({:.0f} %)\n", s.torquesHolding[i].joint,
                         s.torquesHolding[i].peak, s.torquesHolding[i].limit,
                         100 * s.torquesHolding[i].peak / s.torquesHolding[i].limit);
  }
  for (const auto& g : s.goals) {
    out << fmt::format("  goal: {} -> {} ({:.4f})", g.text, g.met ? "met" : "NOT met", g.value);
    if (!g.position.isZero())
      out << fmt::format(", Bottom at ({:.3f}, {:.3f}, {:.3f}) m in the surface's frame",
                         g.position.x(), g.position.y(), g.position.z());
    out << "\n";
  }
  if (!s.phases.empty()) {
    out << "  per-phase tracking of E2/E3 links (rms / max position error, m):\n";
    for (const auto& p : s.phases) {
      std::string links;
      for (const auto& [surface, e] : p.tracking)
        links += fmt::format("  {} {:.3f}/{:.3f}", surface, e.first, e.second);
      out << fmt::format("    [{:6.2f}, {:6.2f}] s {}:{}\n", p.start, p.end, p.name, links);
    }
  }
  if (s.live) {
    const MocapStreamStats& m = s.liveStats;
    out << fmt::format(
        "  live mocap: {} frames received, {} delivered, {} duplicates, {} reordered, {} late, "
        "{} missing, {} malformed, {} implausible; waited for frames {} ticks\n",
        m.received, m.delivered, m.duplicates, m.reordered, m.late, m.missing, m.malformed,
        m.implausible, s.liveWaitTicks);
  }
  for (const auto& [surface, mm] : s.freeExcursionX)
    out << fmt::format("  free {} moved from {:+.3f} to {:+.3f} m along x\n", surface, mm.first,
                       mm.second);
  for (const auto& [name, sl] : s.graspSlip)
    out << fmt::format(
        "  grasp {} slipped on the carried object: {:.1f} mm (largest at t = {:.2f} s), {:.1f} "
        "deg\n",
        name, 1000 * sl.translation, sl.time, sl.rotation * 180 / std::numbers::pi);
  if (!s.contactLoads.empty()) {
    out << "  robot contact loads (normal force, N: planned by the QP / simulated):\n";
    for (const auto& [name, l] : s.contactLoads) {
      out << fmt::format("    {:<18} {:6.2f} s  mean {:6.1f} / {:6.1f}  max {:6.1f} / {:6.1f}",
                         name, l.seconds, l.plannedMean, l.simMean, l.plannedMax, l.simMax);
      if (l.heldSeconds > 0)
        out << fmt::format("  holding an object {:.2f} s: mean {:.1f} / {:.1f} (error {:.1f})",
                           l.heldSeconds, l.plannedMeanHeld, l.simMeanHeld, l.errorMeanHeld);
      out << "\n";
    }
  }
  for (const auto& [name, t] : s.objectTracking)
    out << fmt::format(
        "  plan of {} against the simulated one over {:.2f} s: position {:.1f} mm, attitude "
        "{:.3f} rad, joints {:.3f} (at t = {:.2f} s)\n",
        name, t.seconds, 1000 * t.maxPositionError, t.maxAngleError, t.maxJointError,
        t.maxJointErrorTime);
  for (const auto& [name, e] : s.estimates)
    out << fmt::format(
        "  estimate of {}: mass {:.3f} ± {:.3f} kg (told {:.3f}), CoM [{:.3f} {:.3f} {:.3f}] m, "
        "{} samples, taken by the QP {} times\n",
        name, e.final.inertia.mass(), e.final.massStd, e.believedMassKg, e.final.inertia.com().x(),
        e.final.inertia.com().y(), e.final.inertia.com().z(), e.final.samples, e.published);
  for (const auto& e : s.events) out << "  event: " << e << "\n";
  for (const auto& f : s.snapshots) out << "  snapshot: " << f << "\n";
}

}  // namespace mrqp
