#include "sim/report.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wmr::report {

std::uint64_t refused(const robot::GuardCounters& g) {
  return g.non_finite + g.out_of_range + g.out_of_sequence + g.stale;
}

std::string guard_warning(const robot::GuardCounters& g) {
  const std::uint64_t n = refused(g);
  if (n == 0 && g.watchdog_stops == 0) return "";
  std::string s = "the robot refused " + std::to_string(n) + " of " +
                  std::to_string(n + g.accepted) + " commands";
  if (n > 0) {
    s += " (stale " + std::to_string(g.stale) + ", out of sequence " +
         std::to_string(g.out_of_sequence) + ", out of range " + std::to_string(g.out_of_range) +
         ", non-finite " + std::to_string(g.non_finite) + ")";
  }
  s += "; its watchdog stopped the wheels in " + std::to_string(g.watchdog_stops) + " periods";
  return s;
}

namespace {
nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
nlohmann::json pose_json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
}

nlohmann::json guard_json(const robot::GuardCounters& g) {
  return {{"accepted", g.accepted},
          {"refused", refused(g)},
          {"non_finite", g.non_finite},
          {"out_of_range", g.out_of_range},
          {"out_of_sequence", g.out_of_sequence},
          {"stale", g.stale},
          {"watchdog_stops", g.watchdog_stops},
          {"estopped", g.estopped},
          {"limited", g.limited}};
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string fmt_opt(const char* f, const std::optional<double>& v, const char* none = "-") {
  return v ? fmt(f, *v) : std::string(none);
}
}  // namespace

nlohmann::json to_json(const sim::RunResult& r) {
  const auto& m = r.metrics;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : r.steps) {
    steps.push_back({{"label", s.label},
                     {"t_start", s.t_start},
                     {"t_end", s.t_end},
                     {"ended_by", s.ended_by},
                     {"ok", s.ok}});
  }
  return {{"scenario", r.plan.name},
          {"law", r.plan.law},
          {"profile", r.config.profile},
          {"seed", r.config.robot.seed},
          {"period_s", r.config.period_s},
          {"ok", r.ok},
          {"duration_s", m.duration_s},
          {"mean_ep_m", optional_number(m.mean_ep_m)},
          {"max_ep_m", optional_number(m.max_ep_m)},
          {"settle_s", optional_number(m.settle_s)},
          {"inversions", m.inversions},
          {"path_m", m.path_m},
          {"sat_v_s", m.sat_v_s},
          {"sat_w_s", m.sat_w_s},
          {"final", pose_json(m.final_estimate)},
          {"final_true", pose_json(m.final_truth)},
          {"final_error", pose_json(m.final_error)},
          {"odometry_error_m", m.odometry_error_m},
          {"frames_lost", m.frames_lost},
          {"guard", guard_json(r.guard)},
          {"steps", steps}};
}

std::string table(const std::vector<sim::RunResult>& runs) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line,
                "%-17s %-17s %-10s %8s %9s %9s %8s %4s %7s %6s %6s %9s %7s %6s\n", "scenario",
                "law", "profile", "time_s", "mean_ep", "max_ep", "settle_s", "inv", "path_m",
                "sat_v", "sat_w", "odo_err", "refused", "wd_stp");
  os << line;
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    std::snprintf(
        line, sizeof line,
        "%-17s %-17s %-10s %8.2f %9s %9s %8s %4d %7.3f %6.2f %6.2f %9s %7llu %6llu%s\n",
        r.plan.name.c_str(), r.plan.law.c_str(), r.config.profile.c_str(), m.duration_s,
        fmt_opt("%.2fcm", m.mean_ep_m ? std::optional(*m.mean_ep_m * 100) : std::nullopt).c_str(),
        fmt_opt("%.2fcm", m.max_ep_m ? std::optional(*m.max_ep_m * 100) : std::nullopt).c_str(),
        fmt_opt("%.2f", m.settle_s,
                r.plan.steps.front().kind == sim::StepKind::kTrack ? "-" : "never")
            .c_str(),
        m.inversions, m.path_m, m.sat_v_s, m.sat_w_s,
        fmt("%.2fcm", m.odometry_error_m * 100).c_str(),
        static_cast<unsigned long long>(refused(r.guard)),
        static_cast<unsigned long long>(r.guard.watchdog_stops), r.ok ? "" : "  FAILED");
    os << line;
    if (!r.ok && !r.steps.empty()) os << "    " << r.steps.back().ended_by << "\n";
    if (refused(r.guard) > 0) os << "    " << guard_warning(r.guard) << "\n";
  }
  return os.str();
}

void write_csv(const sim::RunResult& r, const std::filesystem::path& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f << "t,step,task_t,x,y,theta,x_est,y_est,theta_est,x_ref,y_ref,theta_ref,v_ref,omega_ref,"
       "v_nom,omega_nom,v_cmd,omega_cmd,sigma,v_sat,omega_sat,status,e1,e2,e3,xi,phase,measured\n";
  f.precision(9);
  for (const auto& row : r.trace) {
    const auto& ref = row.reference;
    const auto& law = row.law;
    f << row.t << ',' << row.step << ',' << row.task_t << ',' << row.truth.x << ',' << row.truth.y
      << ',' << row.truth.theta << ',' << row.estimate.x << ',' << row.estimate.y << ','
      << row.estimate.theta << ',' << ref.pose.x << ',' << ref.pose.y << ',' << ref.pose.theta
      << ',' << ref.feedforward.v << ',' << ref.feedforward.omega << ',' << law.command.v << ','
      << law.command.omega << ',' << row.sent.v << ',' << row.sent.omega << ',' << row.scaled.sigma
      << ',' << row.scaled.v_saturated << ',' << row.scaled.omega_saturated << ','
      << control::to_string(law.status) << ',' << law.internals.error[0] << ','
      << law.internals.error[1] << ',' << law.internals.error[2] << ',' << law.internals.xi << ','
      << law.internals.phase << ',' << row.measured << '\n';
  }
  if (!f) throw std::runtime_error("error writing " + path.string());
}

}  // namespace wmr::report
