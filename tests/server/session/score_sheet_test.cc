#include "server/session/score_sheet.h"

#include <gtest/gtest.h>

namespace odori::session {
namespace {

protocol::ScoreSubmit ScoreOf(const std::string& candidate, const std::string& score_id,
                              int retention) {
  protocol::ScoreSubmit s;
  s.candidate = candidate;
  s.score_id = score_id;
  s.scores = {{"basic feature retention", retention}, {"innovation", 5}};
  return s;
}

TEST(ScoreSheetTest, PairsOfEvaluatorAndCandidateNeverRunTogether) {
  EXPECT_NE(ScoreSheet::PairKey("ab", "c"), ScoreSheet::PairKey("a", "bc"));
  EXPECT_EQ(ScoreSheet::PairKey("e1", "g0c1"), ScoreSheet::PairKey("e1", "g0c1"));
}

TEST(ScoreSheetTest, KeepsEveryScoreAndWhoHasScoredWhatThisGeneration) {
  ScoreSheet sheet;
  sheet.BeginGeneration();
  sheet.Give(3);
  EXPECT_EQ(sheet.Record(ScoreSheet::PairKey("e1", "g0c0"), "e1", ScoreOf("g0c0", "a", 7), 0), 1u);
  EXPECT_EQ(sheet.Record(ScoreSheet::PairKey("e1", "g0c1"), "e1", ScoreOf("g0c1", "b", 3), 0), 2u);
  EXPECT_EQ(sheet.Record(ScoreSheet::PairKey("e2", "g0c0"), "e2", ScoreOf("g0c0", "c", 9), 0), 1u);
  EXPECT_EQ(sheet.unscored(), 0u);
  EXPECT_EQ(sheet.DoneBy("e1"), 2u);
  EXPECT_TRUE(sheet.HasScored(ScoreSheet::PairKey("e2", "g0c0")));
  EXPECT_FALSE(sheet.HasScored(ScoreSheet::PairKey("e2", "g0c1")));
  ASSERT_NE(sheet.Find("e1", "b"), nullptr);
  EXPECT_EQ(sheet.Find("e1", "b")->candidate, "g0c1");
  EXPECT_EQ(sheet.Find("e2", "b"), nullptr);  // a score_id is its evaluator's own
  EXPECT_EQ(sheet.ScoreOf(ScoreSheet::PairKey("e2", "g0c0"))->scores[0].second, 9);

  // A new generation forgets who scored what, not the scores.
  sheet.BeginGeneration();
  EXPECT_EQ(sheet.DoneBy("e1"), 0u);
  EXPECT_FALSE(sheet.HasScored(ScoreSheet::PairKey("e1", "g0c0")));
  EXPECT_EQ(sheet.ScoreOf(ScoreSheet::PairKey("e1", "g0c0")), nullptr);
  EXPECT_EQ(sheet.size(), 3u);
  EXPECT_EQ(sheet.ScoresBy("e1"), 2u);
  EXPECT_NE(sheet.Find("e1", "a"), nullptr);
}

TEST(ScoreSheetTest, TwoEvaluatorsMayNumberTheirScoresAlike) {
  ScoreSheet sheet;
  sheet.Give(2);
  sheet.Record(ScoreSheet::PairKey("e1", "g0c0"), "e1", ScoreOf("g0c0", "1", 7), 0);
  sheet.Record(ScoreSheet::PairKey("e2", "g0c1"), "e2", ScoreOf("g0c1", "1", 2), 0);
  EXPECT_EQ(sheet.size(), 2u);
  EXPECT_EQ(sheet.Find("e1", "1")->candidate, "g0c0");
  EXPECT_EQ(sheet.Find("e2", "1")->candidate, "g0c1");
  EXPECT_EQ(sheet.Find("e2", "1")->score_id, "1");
}

TEST(ScoreSheetTest, RatingsAreOneGenerationsCandidatesByEvaluators) {
  ScoreSheet sheet;
  sheet.Give(4);
  sheet.Record(ScoreSheet::PairKey("e1", "g0c0"), "e1", ScoreOf("g0c0", "a", 7), 0);
  sheet.Record(ScoreSheet::PairKey("e2", "g0c1"), "e2", ScoreOf("g0c1", "b", 2), 0);
  sheet.BeginGeneration();
  sheet.Give(1);
  sheet.Record(ScoreSheet::PairKey("e1", "g1c0"), "e1", ScoreOf("g1c0", "c", 4), 1);
  const RatingTable table =
      sheet.Ratings(0, "basic feature retention", {"g0c0", "g0c1"}, {"e1", "e2", "e3"});
  ASSERT_EQ(table.size(), 2u);
  ASSERT_EQ(table[0].size(), 3u);
  EXPECT_EQ(table[0][0], 7.0);
  EXPECT_FALSE(table[0][1].has_value());
  EXPECT_EQ(table[1][1], 2.0);
  EXPECT_FALSE(table[1][2].has_value());  // e3 scored nothing
  // Generation 1's score is not generation 0's.
  EXPECT_EQ(sheet.Ratings(1, "basic feature retention", {"g1c0"}, {"e1"})[0][0], 4.0);
  EXPECT_FALSE(sheet.Ratings(0, "innovation", {"g1c0"}, {"e1"})[0][0].has_value());
}

}  // namespace
}  // namespace odori::session
