// What the report says about teams, on small synthetic report.json values.
#include "report_teams.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace rendezvous::cli {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Four robots: {0,1,2} formed at 41 s from {0,1} at 20 s; robot 3 alone.
const char* kThreeAndOne = R"({
  "robots": 4,
  "teams": [
    {"robots": [0, 1, 2], "cost_distributed": 1.5, "cost_centralized": 1.25,
     "iterations": {"rotation": 12, "pose": 30, "refine": 0}, "messages": 400,
     "bytes_sent": {"total": 52000}},
    {"robots": [3], "cost_distributed": 0.5, "cost_centralized": 0.5}],
  "timeline": [
    {"t_s": 41, "robots": [0, 1, 2], "constraints_added": 2, "cost": 1.5, "ate_m": 0.12},
    {"t_s": 20, "robots": [0, 1], "constraints_added": 3, "cost": 0.75, "ate_m": 0.2}]
})";

const char* kNobody = R"({
  "robots": 3,
  "teams": [{"robots": [0]}, {"robots": [1]}, {"robots": [2]}],
  "timeline": []
})";

TEST(ReportTeams, HeadlineSaysWhichTeamsFormedAndWhen) {
  const Json r = ParseJson(kThreeAndOne);
  EXPECT_EQ(TeamsHeadline(r),
            "Teams formed: {0,1,2} at t = 41 s (from {0,1} at t = 20 s); {3} alone.");
  EXPECT_EQ(LoneRobots(r), (std::vector<uint32_t>{3}));
}

TEST(ReportTeams, NoTeamIsSaidPlainly) {
  const Json r = ParseJson(kNobody);
  EXPECT_EQ(TeamsHeadline(r), "No team formed: {0}, {1}, {2} each mapped alone.");
  const std::string s = TeamSummary(r);
  EXPECT_TRUE(Contains(s, "WARNING: robot 0 never joined anyone")) << s;
  EXPECT_TRUE(Contains(s, "WARNING: robot 2 never joined anyone")) << s;
  const std::string h = TeamsHeadlineHtml(r);
  EXPECT_TRUE(Contains(h, "class='headline bad'")) << h;
  EXPECT_TRUE(Contains(h, "class='warning'")) << h;
  EXPECT_TRUE(Contains(TimelineSvg(r), "no timeline"));
}

TEST(ReportTeams, SummaryListsEveryTeamWithItsNumbers) {
  const std::string s = TeamSummary(ParseJson(kThreeAndOne));
  EXPECT_TRUE(Contains(s, "Teams formed: {0,1,2} at t = 41 s")) << s;
  EXPECT_TRUE(Contains(s, "WARNING: robot 3 never joined anyone")) << s;
  EXPECT_FALSE(Contains(s, "WARNING: robot 0")) << s;
  // No constraint count in the team record: the timeline's entries add up to 5.
  EXPECT_TRUE(Contains(s,
                       "team {0,1,2}: 5 inter-robot constraints, cost 1.5 (centralized 1.25), "
                       "DGS iterations 12 rotation + 30 pose"))
      << s;
}

TEST(ReportTeams, TableHasOneRowPerTeamAndMarksLoneRobots) {
  const std::string t = TeamsTableHtml(ParseJson(kThreeAndOne));
  EXPECT_TRUE(Contains(t,
                       "<td>{0,1,2}</td><td>41 s</td><td>5</td><td>1.5</td><td>1.25</td>"
                       "<td>12 rotation + 30 pose</td><td>400</td><td>52000</td>"))
      << t;
  EXPECT_TRUE(Contains(t, "<tr class='alone'><td>{3} alone</td><td>never</td>")) << t;
}

TEST(ReportTeams, RecordedConstraintCountWins) {
  Json r =
      ParseJson(R"({"robots": 2, "teams": [{"robots": [0, 1], "inter_robot_constraints": 7}]})");
  EXPECT_TRUE(Contains(TeamSummary(r), "7 inter-robot constraints"));
}

TEST(ReportTeams, WithoutTimelineTheTeamsStillShowAndTimesAreUnknown) {
  const Json r = ParseJson(R"({"robots": 3, "teams": [{"robots": [0, 2]}, {"robots": [1]}]})");
  EXPECT_EQ(
      TeamsHeadline(r),
      "Teams formed: {0,2}; {1} alone (report.json has no timeline: formation times unknown).");
  EXPECT_TRUE(Contains(TimelineSvg(r), "no timeline"));
  EXPECT_TRUE(Contains(TeamsTableHtml(r), "<td>{0,2}</td><td>&#8211;</td>"));
}

TEST(ReportTeams, WithoutTeamsTheTimelineGivesThem) {
  const Json r = ParseJson(R"({"robots": 4, "timeline": [
    {"t_s": 5, "robots": [0, 1]}, {"t_s": 9, "robots": [2, 3]}, {"t_s": 30, "robots": [1, 2, 0, 3]}]})");
  EXPECT_EQ(TeamsHeadline(r),
            "Teams formed: {0,1,2,3} at t = 30 s (from {0,1} at t = 5.0 s, {2,3} at t = 9.0 s).");
  EXPECT_TRUE(LoneRobots(r).empty());
}

TEST(ReportTeams, TimelinePlotHasAPanelPerQuantityAndTheFormationEvent) {
  const std::string svg = TimelineSvg(ParseJson(kThreeAndOne));
  for (const char* title : {"team size", "inter-robot constraints (total)", "cost", "ATE m"}) {
    EXPECT_TRUE(Contains(svg, std::string(">") + title + "</text>")) << title;
  }
  EXPECT_TRUE(Contains(svg, "stroke-dasharray='4,3'"));  // the formation at 41 s
  EXPECT_TRUE(Contains(svg, "<title>t = 20 s: 0.2</title>"));
  EXPECT_EQ(svg.rfind("<svg"), 0u);
  EXPECT_FALSE(Contains(svg, "nan"));
}

TEST(ReportTeams, MalformedFieldsAreIgnoredNotFatal) {
  const Json r =
      ParseJson(R"({"robots": 2, "teams": {"a": 1}, "timeline": [{"robots": ["x"]}, 3]})");
  EXPECT_EQ(TeamsHeadline(r), "No team formed: {0}, {1} each mapped alone.");
  EXPECT_TRUE(Contains(TimelineSvg(r), "no timeline"));
  EXPECT_EQ(TeamsHeadline(ParseJson("{}")), "No robots in report.json.");
}

TEST(ReportTeams, HtmlEscapeEscapesMarkup) {
  EXPECT_EQ(HtmlEscape("a<b & 'c'>\""), "a&lt;b &amp; &#39;c&#39;&gt;&quot;");
}

TEST(ReportTeams, OnlineRunsTableShowsWarmStartsRefinementAndMarksBadRatios) {
  const Json r = ParseJson(R"({"robots": 2, "timeline": [
    {"run": 2, "t_s": 50, "t_end_s": 52, "robots": [0, 1], "constraints": 4, "warm_start": true,
     "rounds": {"rotation": 0, "pose": 0, "refine_steps": 3, "refine_exchanges": 90},
     "cost": 10, "cost_centralized": 10, "ate_m": 0.1, "ate_ratio": 1.0},
    {"run": 1, "t_s": 20, "t_end_s": 23, "robots": [0, 1], "constraints": 3,
     "rounds": {"rotation": 4, "pose": 5}, "cost": 7, "cost_centralized": 6, "ate_m": 0.3, "ate_ratio": 1.2}],
    "online_runs_abandoned": [{"run": 3, "t_s": 60, "reason": "robot 0: the link to robot 1 went down"}]})");
  const std::string h = OnlineRunsTableHtml(r);
  EXPECT_TRUE(Contains(h, "<td>warm</td>")) << h;
  EXPECT_TRUE(Contains(h, "<td>two stages</td>")) << h;
  EXPECT_TRUE(Contains(h, "3 / 90")) << h;
  EXPECT_TRUE(Contains(h, "class='alone'")) << "a ratio above 1.01 is red: " << h;
  EXPECT_LT(h.find("<td>20</td>"), h.find("<td>50</td>")) << "in clock order: " << h;
  EXPECT_TRUE(Contains(h, "run 3 at t = 60 s: robot 0: the link to robot 1 went down")) << h;
  EXPECT_TRUE(Contains(OnlineRunsTableHtml(ParseJson(kNobody)), "No team run completed"))
      << "empty timeline";
}

}  // namespace
}  // namespace rendezvous::cli
