// The teams of an object run as the report states them: which formed and when (from
// report.json's `timeline`, else its `teams`), which robots stayed alone, a table and a plot.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/interfaces/json.h"

namespace rendezvous::cli {

/// A team of robots and when it reached its final membership.
struct TeamFormation {
  std::set<uint32_t> robots;
  double formed_at_s = -1.0;               ///< clock s; < 0 when unknown (no timeline)
  std::vector<std::string> earlier_steps;  ///< "{0,1} at t = 20 s", smaller teams it grew from
};

/// Final teams of `report` (its `teams`, else the largest sets of its `timeline`, else every
/// robot alone), with formation times from `timeline` when present. Sorted by lowest robot id.
std::vector<TeamFormation> TeamFormations(const Json& report);
/// Robot ids that are in no team of two or more.
std::vector<uint32_t> LoneRobots(const Json& report);
/// One sentence, e.g. "Teams formed: {0,1,2} at t = 41 s; {3} alone." or "No team formed: ...".
std::string TeamsHeadline(const Json& report);
/// "{0,1,2}".
std::string RobotSet(const std::set<uint32_t>& robots);

/// The same facts as the HTML, as a few plain-text lines for the terminal (ends with '\n').
std::string TeamSummary(const Json& report);

/// HTML fragments of report.html: the headline and one red warning per lone robot; the teams
/// table; an SVG of the timeline (team size and constraints, cost, ATE over clock time), or a
/// sentence saying that report.json has no timeline.
std::string TeamsHeadlineHtml(const Json& report);
std::string TeamsTableHtml(const Json& report);
std::string TimelineSvg(const Json& report);
/// The online team runs as a table (start and end, robots, constraints, warm start,
/// iterations, cost and ATE against the centralized optimum), and the abandoned runs; a run
/// whose ATE ratio exceeds 1.01 is marked in red.
std::string OnlineRunsTableHtml(const Json& report);
/// Escapes &, <, >, ' and " for HTML text and attributes.
std::string HtmlEscape(const std::string& text);

}  // namespace rendezvous::cli
