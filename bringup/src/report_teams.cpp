// The teams of an object run as the report states them (see report_teams.h).
#include "report_teams.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <utility>

namespace rendezvous::cli {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const char* kTeamColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                             "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

double NumberOr(const Json* j, const std::string& key, double fallback = kNan) {
  if (!j) return fallback;
  const Json* v = JsonFind(*j, key);
  return v && v->is_number() ? v->get<double>() : fallback;
}

std::set<uint32_t> RobotsOf(const Json& entry) {
  std::set<uint32_t> out;
  const Json* r = JsonFind(entry, "robots");
  if (!r || !r->is_array()) return out;
  for (const auto& v : *r) {
    if (v.is_number() && v.get<double>() >= 0) out.insert(static_cast<uint32_t>(v.get<double>()));
  }
  return out;
}

// The array report[key], or an empty one.
const Json& ItemsOf(const Json& report, const std::string& key) {
  static const Json kNone = Json::array();
  const Json* j = JsonFind(report, key);
  return j && j->is_array() ? *j : kNone;
}

// Timeline entries with a clock time and robots, in time order.
std::vector<std::pair<double, const Json*>> Timeline(const Json& report) {
  std::vector<std::pair<double, const Json*>> out;
  for (const auto& e : ItemsOf(report, "timeline")) {
    const double t = NumberOr(&e, "t_s");
    if (std::isfinite(t)) out.emplace_back(t, &e);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

bool Subset(const std::set<uint32_t>& a, const std::set<uint32_t>& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), std::fabs(t) >= 10 ? "%.0f" : "%.1f", t);
  return buf;
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "&#8211;";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// The team record of `report.teams` with exactly these robots, or nullptr.
const Json* TeamRecord(const Json& report, const std::set<uint32_t>& robots) {
  for (const auto& t : ItemsOf(report, "teams")) {
    if (RobotsOf(t) == robots) return &t;
  }
  return nullptr;
}

// Inter-robot constraints of a team: its record's count, else the sum of its timeline entries.
double ConstraintsOf(const Json& report, const std::set<uint32_t>& robots) {
  const Json* rec = TeamRecord(report, robots);
  for (const char* k : {"inter_robot_constraints", "constraints"}) {
    const double v = NumberOr(rec, k);
    if (std::isfinite(v)) return v;
  }
  double sum = 0;
  bool any = false;
  for (const auto& [t, e] : Timeline(report)) {
    const double c = NumberOr(e, "constraints_added");
    const std::set<uint32_t> r = RobotsOf(*e);
    if (std::isfinite(c) && !r.empty() && Subset(r, robots)) {
      sum += c;
      any = true;
    }
  }
  return any ? sum : kNan;
}

// DGS iterations: a number, or {rotation, pose, refine} as "12 rotation + 30 pose".
std::string IterationsOf(const Json* team) {
  const Json* it = team ? JsonFind(*team, "iterations") : nullptr;
  if (!it) return "&#8211;";
  if (it->is_number()) return Number(it->get<double>());
  if (!it->is_object()) return "&#8211;";
  std::string out;
  for (const auto& [name, v] : it->items()) {
    if (!v.is_number() || (name == "refine" && v.get<double>() == 0)) continue;
    out += (out.empty() ? "" : " + ") + Number(v.get<double>()) + " " + name;
  }
  return out.empty() ? "&#8211;" : out;
}

std::string FormationText(const TeamFormation& f) {
  std::string s = RobotSet(f.robots);
  if (f.formed_at_s >= 0) s += " at t = " + Seconds(f.formed_at_s) + " s";
  if (!f.earlier_steps.empty()) {
    s += " (from ";
    for (size_t i = 0; i < f.earlier_steps.size(); ++i) s += (i ? ", " : "") + f.earlier_steps[i];
    s += ")";
  }
  return s;
}

}  // namespace

std::string RobotSet(const std::set<uint32_t>& robots) {
  std::string s = "{";
  for (uint32_t r : robots) s += (s.size() > 1 ? "," : "") + std::to_string(r);
  return s + "}";
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '\'':
        out += "&#39;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<TeamFormation> TeamFormations(const Json& report) {
  const auto timeline = Timeline(report);
  std::vector<std::set<uint32_t>> sets;
  for (const auto& t : ItemsOf(report, "teams")) {
    if (!RobotsOf(t).empty()) sets.push_back(RobotsOf(t));
  }
  if (sets.empty()) {  // no teams: teams only grow, so overlapping timeline sets are one team
    for (const auto& [t, e] : timeline) {
      std::set<uint32_t> merged = RobotsOf(*e);
      if (merged.empty()) continue;
      std::vector<std::set<uint32_t>> rest;
      for (auto& s : sets) {
        std::vector<uint32_t> common;
        std::set_intersection(s.begin(), s.end(), merged.begin(), merged.end(),
                              std::back_inserter(common));
        if (common.empty()) {
          rest.push_back(s);
        } else {
          merged.insert(s.begin(), s.end());
        }
      }
      rest.push_back(merged);
      sets = rest;
    }
  }
  std::set<uint32_t> seen;
  for (const auto& s : sets) seen.insert(s.begin(), s.end());
  const double n = NumberOr(&report, "robots", 0.0);
  for (uint32_t r = 0; r < static_cast<uint32_t>(std::max(0.0, n)); ++r) {
    if (!seen.count(r)) sets.push_back({r});
  }
  std::vector<TeamFormation> out;
  for (const auto& s : sets) {
    TeamFormation f;
    f.robots = s;
    if (s.size() >= 2) {
      std::vector<std::set<uint32_t>> steps;
      for (const auto& [t, e] : timeline) {
        const std::set<uint32_t> r = RobotsOf(*e);
        if (r == s) {
          f.formed_at_s = t;
          break;
        }
        if (r.size() >= 2 && Subset(r, s) &&
            std::find(steps.begin(), steps.end(), r) == steps.end()) {
          steps.push_back(r);
          f.earlier_steps.push_back(RobotSet(r) + " at t = " + Seconds(t) + " s");
        }
      }
      if (f.formed_at_s < 0) f.earlier_steps.clear();  // the final membership was never logged
    }
    out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const TeamFormation& a, const TeamFormation& b) {
    return *a.robots.begin() < *b.robots.begin();
  });
  return out;
}

std::vector<uint32_t> LoneRobots(const Json& report) {
  std::vector<uint32_t> out;
  for (const auto& f : TeamFormations(report)) {
    if (f.robots.size() == 1) out.push_back(*f.robots.begin());
  }
  return out;
}

std::string TeamsHeadline(const Json& report) {
  const auto formations = TeamFormations(report);
  if (formations.empty()) return "No robots in report.json.";
  std::string teams, alone;
  bool timeline = !Timeline(report).empty();
  for (const auto& f : formations) {
    if (f.robots.size() >= 2) {
      teams += (teams.empty() ? "" : "; ") + FormationText(f);
    } else {
      alone += (alone.empty() ? "" : ", ") + RobotSet(f.robots);
    }
  }
  if (teams.empty()) return "No team formed: " + alone + " each mapped alone.";
  std::string s = "Teams formed: " + teams;
  if (!alone.empty()) s += "; " + alone + " alone";
  if (!timeline) s += " (report.json has no timeline: formation times unknown)";
  return s + ".";
}

std::string TeamSummary(const Json& report) {
  std::ostringstream s;
  s << TeamsHeadline(report) << "\n";
  for (uint32_t r : LoneRobots(report)) {
    s << "WARNING: robot " << r
      << " never joined anyone (its map was aligned to the world on its own)\n";
  }
  for (const auto& f : TeamFormations(report)) {
    if (f.robots.size() < 2) continue;
    const Json* rec = TeamRecord(report, f.robots);
    s << "  team " << RobotSet(f.robots) << ": ";
    const double c = ConstraintsOf(report, f.robots);
    s << (std::isfinite(c) ? std::to_string(static_cast<long>(c)) : std::string("?"))
      << " inter-robot constraints";
    const double cd = NumberOr(rec, "cost_distributed"), cc = NumberOr(rec, "cost_centralized");
    if (std::isfinite(cd)) s << ", cost " << Number(cd);
    if (std::isfinite(cc)) s << " (centralized " << Number(cc) << ")";
    const std::string it = IterationsOf(rec);
    if (it != "&#8211;") s << ", DGS iterations " << it;
    s << "\n";
  }
  return s.str();
}

std::string TeamsHeadlineHtml(const Json& report) {
  const auto formations = TeamFormations(report);
  const bool none = std::none_of(formations.begin(), formations.end(),
                                 [](const TeamFormation& f) { return f.robots.size() >= 2; });
  std::ostringstream h;
  h << "<p class='headline" << (none ? " bad" : "") << "'>" << HtmlEscape(TeamsHeadline(report))
    << "</p>";
  const std::vector<uint32_t> lone = LoneRobots(report);
  for (uint32_t r : lone)
    h << "<p class='warning'>&#9888; robot " << r << " never joined anyone.</p>";
  if (!lone.empty()) {
    h << "<p class='bad'>A robot alone keeps its map in its own frame. Below, its trajectory and "
         "objects are "
         "aligned to the world on their own: they look right but share no frame with any other "
         "robot.</p>";
  }
  return h.str();
}

std::string TeamsTableHtml(const Json& report) {
  std::ostringstream h;
  h << "<table><tr><th>team</th><th>formed at</th><th>inter-robot constraints</th><th>cost "
       "distributed</th>"
       "<th>cost centralized</th><th>DGS iterations</th><th>messages</th><th>bytes sent</th></tr>";
  for (const auto& f : TeamFormations(report)) {
    const Json* rec = TeamRecord(report, f.robots);
    const bool alone = f.robots.size() < 2;
    const Json* bytes = rec ? JsonFind(*rec, "bytes_sent") : nullptr;
    const double b = bytes && bytes->is_number() ? bytes->get<double>() : NumberOr(bytes, "total");
    h << "<tr" << (alone ? " class='alone'" : "") << "><td>" << RobotSet(f.robots)
      << (alone ? " alone" : "") << "</td><td>"
      << (alone                ? "never"
          : f.formed_at_s >= 0 ? Seconds(f.formed_at_s) + " s"
                               : "&#8211;")
      << "</td><td>" << Number(ConstraintsOf(report, f.robots)) << "</td><td>"
      << Number(NumberOr(rec, "cost_distributed")) << "</td><td>"
      << Number(NumberOr(rec, "cost_centralized")) << "</td><td>" << IterationsOf(rec)
      << "</td><td>" << Number(NumberOr(rec, "messages")) << "</td><td>" << Number(b)
      << "</td></tr>";
  }
  h << "</table>";
  return h.str();
}

std::string OnlineRunsTableHtml(const Json& report) {
  const auto timeline = Timeline(report);
  std::ostringstream h;
  if (timeline.empty()) {
    h << "<p class='bad'>No team run completed during the mission.</p>";
  } else {
    h << "<table><tr><th>run</th><th>t start s</th><th>t end "
         "s</th><th>robots</th><th>constraints</th><th>start</th>"
         "<th>rounds: rotation + pose</th><th>refinement: steps / "
         "exchanges</th><th>cost</th><th>cost centralized</th>"
         "<th>ATE m</th><th>ATE ratio</th></tr>";
    for (const auto& [t, e] : timeline) {
      std::set<uint32_t> robots;
      if (const Json* r = JsonFind(*e, "robots"); r && r->is_array()) {
        for (const auto& v : *r) {
          if (v.is_number()) robots.insert(static_cast<uint32_t>(v.get<double>()));
        }
      }
      const Json* rounds = JsonFind(*e, "rounds");
      const Json* warm = JsonFind(*e, "warm_start");
      const double ratio = NumberOr(e, "ate_ratio");
      h << "<tr" << (ratio > 1.01 ? " class='alone'" : "") << "><td>" << Number(NumberOr(e, "run"))
        << "</td><td>" << Seconds(t) << "</td><td>" << Seconds(NumberOr(e, "t_end_s"))
        << "</td><td>" << RobotSet(robots) << "</td><td>" << Number(NumberOr(e, "constraints"))
        << "</td><td>" << (warm && warm->is_boolean() && warm->get<bool>() ? "warm" : "two stages")
        << "</td><td>" << Number(NumberOr(rounds, "rotation")) << " + "
        << Number(NumberOr(rounds, "pose")) << "</td><td>"
        << Number(NumberOr(rounds, "refine_steps")) << " / "
        << Number(NumberOr(rounds, "refine_exchanges")) << "</td><td>"
        << Number(NumberOr(e, "cost")) << "</td><td>" << Number(NumberOr(e, "cost_centralized"))
        << "</td><td>" << Number(NumberOr(e, "ate_m")) << "</td><td>" << Number(ratio)
        << "</td></tr>";
    }
    h << "</table>";
  }
  const Json& abandoned = ItemsOf(report, "online_runs_abandoned");
  if (!abandoned.empty()) {
    h << "<p>Abandoned runs (a member left radio range or joined another run):</p><ul>";
    for (const auto& a : abandoned) {
      const Json* why = JsonFind(a, "reason");
      h << "<li>run " << Number(NumberOr(&a, "run")) << " at t = " << Seconds(NumberOr(&a, "t_s"))
        << " s: " << HtmlEscape(why && why->is_string() ? why->get<std::string>() : "?") << "</li>";
    }
    h << "</ul>";
  }
  return h.str();
}

std::string TimelineSvg(const Json& report) {
  const auto timeline = Timeline(report);
  if (timeline.empty()) {
    return "<p>report.json has no timeline (a run from before it was recorded): no plot over "
           "time.</p>";
  }
  const auto formations = TeamFormations(report);
  double t_max = 1.0;
  for (const auto& [t, e] : timeline) t_max = std::max(t_max, t);
  // Ticks at 1, 2 or 5 times a power of ten, about five of them; the axis ends on one.
  const double raw = t_max / 5, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double tick = raw / mag <= 1   ? mag
                      : raw / mag <= 2 ? 2 * mag
                      : raw / mag <= 5 ? 5 * mag
                                       : 10 * mag;
  t_max = tick * std::ceil(t_max * 1.02 / tick);
  const double w = 560, left = 60, right = 20, top = 44, panel = 90, gap = 30;
  auto X = [&](double t) { return left + (w - left - right) * std::max(0.0, t) / t_max; };
  // One series per team: (t, value) of its timeline entries.
  struct Panel {
    std::string title;
    std::function<double(const Json&, double*)> value;  // NaN: no point; accumulator per team
    bool step;
  };
  const std::vector<Panel> panels = {
      {"team size", [](const Json& e, double*) { return static_cast<double>(RobotsOf(e).size()); },
       true},
      {"inter-robot constraints (total)",
       [](const Json& e, double* acc) {
         const double c = NumberOr(&e, "constraints_added");
         if (std::isfinite(c)) *acc += c;
         return *acc;
       },
       true},
      {"cost", [](const Json& e, double*) { return NumberOr(&e, "cost"); }, false},
      {"ATE m", [](const Json& e, double*) { return NumberOr(&e, "ate_m"); }, false}};
  std::ostringstream s;
  // Legend: one colour per team.
  double lx = left;
  for (size_t k = 0; k < formations.size(); ++k) {
    if (formations[k].robots.size() < 2) continue;
    s << "<rect x='" << lx << "' y='6' width='12' height='12' fill='" << kTeamColors[k % 8]
      << "'/><text x='" << lx + 16 << "' y='16'>team " << RobotSet(formations[k].robots)
      << "</text>";
    lx += 40 + 9.0 * RobotSet(formations[k].robots).size();
  }
  for (size_t p = 0; p < panels.size(); ++p) {
    const double y0 = top + p * (panel + gap), y1 = y0 + panel;
    std::vector<std::pair<size_t, std::vector<std::pair<double, double>>>> series;
    double v_max = 0.0;
    for (size_t k = 0; k < formations.size(); ++k) {
      const auto& f = formations[k];
      if (f.robots.size() < 2) continue;
      std::vector<std::pair<double, double>> pts;
      double acc = 0.0;
      for (const auto& [t, e] : timeline) {
        const std::set<uint32_t> r = RobotsOf(*e);
        if (r.empty() || !Subset(r, f.robots)) continue;
        const double v = panels[p].value(*e, &acc);
        if (!std::isfinite(v)) continue;
        pts.emplace_back(t, v);
        v_max = std::max(v_max, v);
      }
      series.emplace_back(k, pts);
    }
    if (v_max <= 0) v_max = 1.0;
    auto Y = [&](double v) { return y1 - (panel - 6) * v / v_max; };
    s << "<text x='" << left << "' y='" << y0 - 4 << "' font-weight='bold'>" << panels[p].title
      << "</text>"
      << "<line x1='" << left << "' y1='" << y1 << "' x2='" << w - right << "' y2='" << y1
      << "' stroke='#444'/>"
      << "<line x1='" << left << "' y1='" << y0 << "' x2='" << left << "' y2='" << y1
      << "' stroke='#444'/>"
      << "<text x='" << left - 4 << "' y='" << Y(v_max) + 4 << "' text-anchor='end'>"
      << Number(v_max) << "</text>"
      << "<text x='" << left - 4 << "' y='" << y1 + 4 << "' text-anchor='end'>0</text>";
    bool any = false;
    for (const auto& [k, pts] : series) {
      if (pts.empty()) continue;
      any = true;
      std::ostringstream line;
      if (panels[p].step)
        line << X(0.0) << "," << Y(p == 0 ? 1.0 : 0.0) << " ";  // before the first
      for (size_t i = 0; i < pts.size(); ++i) {
        if (panels[p].step)
          line << X(pts[i].first) << "," << Y(i ? pts[i - 1].second : p == 0 ? 1.0 : 0.0) << " ";
        line << X(pts[i].first) << "," << Y(pts[i].second) << " ";
      }
      if (panels[p].step) line << X(t_max) << "," << Y(pts.back().second) << " ";
      s << "<polyline points='" << line.str() << "' fill='none' stroke-width='1.5' stroke='"
        << kTeamColors[k % 8] << "'/>";
      for (const auto& [t, v] : pts) {
        s << "<circle cx='" << X(t) << "' cy='" << Y(v) << "' r='2.5' fill='" << kTeamColors[k % 8]
          << "'><title>t = " << Seconds(t) << " s: " << Number(v) << "</title></circle>";
      }
    }
    if (!any) {
      s << "<text x='" << (left + w) / 2 << "' y='" << (y0 + y1) / 2
        << "' text-anchor='middle' fill='#888'>not in "
        << "timeline</text>";
    }
  }
  const double bottom = top + panels.size() * (panel + gap) - gap;
  // Formation events across all panels.
  for (size_t k = 0; k < formations.size(); ++k) {
    if (formations[k].formed_at_s < 0) continue;
    const double x = X(formations[k].formed_at_s);
    s << "<line x1='" << x << "' y1='" << top - 8 << "' x2='" << x << "' y2='" << bottom
      << "' stroke='" << kTeamColors[k % 8] << "' stroke-dasharray='4,3'/>";
  }
  for (double t = 0; t <= t_max + tick / 2; t += tick) {
    for (size_t p = 0; p < panels.size(); ++p) {
      const double y1 = top + p * (panel + gap) + panel;
      s << "<line x1='" << X(t) << "' y1='" << y1 << "' x2='" << X(t) << "' y2='" << y1 + 4
        << "' stroke='#444'/>";
    }
    s << "<text x='" << X(t) << "' y='" << bottom + 16 << "' text-anchor='middle'>" << Number(t)
      << "</text>";
  }
  s << "<text x='" << (left + w - right) / 2 << "' y='" << bottom + 32
    << "' text-anchor='middle'>clock time, s</text>";
  const double h = bottom + 40;
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
      << "' viewBox='0 0 " << w << " " << h << "' font-family='sans-serif' font-size='12'>"
      << s.str() << "</svg>\n";
  return svg.str();
}

}  // namespace rendezvous::cli
