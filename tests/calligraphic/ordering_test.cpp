#include "caligo/calligraphic/ordering.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace caligo::calligraphic {
namespace {

std::vector<Deflection> random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Deflection> p(n);
  for (Deflection& d : p) d = {u(rng), u(rng)};
  return p;
}

bool is_permutation_of(const std::vector<std::uint32_t>& order, std::size_t n) {
  std::vector<std::uint32_t> s = order;
  std::sort(s.begin(), s.end());
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  return s == all;
}

// The acceptance check: on 2000 uniform random points, the per-field ordering is within 5 % of
// the best the same improver reaches from 20 random starts, and beats nearest neighbour.
TEST(BeamOrdering, NearTheBestOfTwentyRandomStarts) {
  const CalligraphicProjector proj = default_projector();
  const BeamOrderer orderer(proj);
  const std::vector<Deflection> pts = random_points(2000, 11);
  const OrderingResult ours = orderer.order(pts);
  ASSERT_TRUE(is_permutation_of(ours.order, pts.size()));
  EXPECT_NEAR(orderer.tour_slew_s(pts, ours.order), ours.slew_s, 1e-12);
  const OrderingResult nn = orderer.nearest_neighbour(pts);
  EXPECT_LT(ours.slew_s, nn.slew_s);
  std::mt19937 rng(5);
  double best = std::numeric_limits<double>::infinity();
  for (int start = 0; start < 20; ++start) {
    std::vector<std::uint32_t> seed(pts.size());
    std::iota(seed.begin(), seed.end(), 0u);
    std::shuffle(seed.begin(), seed.end(), rng);
    best = std::min(best, orderer.order(pts, seed).slew_s);
  }
  EXPECT_LE(ours.slew_s, 1.05 * best) << "ours " << ours.slew_s << " best " << best;
  std::printf(
      "2000 points: nearest neighbour %.4f ms, ordered %.4f ms (%.1f %% less), best of 20 "
      "random starts %.4f ms\n",
      nn.slew_s * 1e3, ours.slew_s * 1e3, 100.0 * (1.0 - ours.slew_s / nn.slew_s), best * 1e3);
}

TEST(BeamOrdering, LastFieldsOrderSeedsTheNext) {
  const CalligraphicProjector proj = default_projector();
  const BeamOrderer orderer(proj);
  std::vector<Deflection> pts = random_points(1000, 3);
  const OrderingResult first = orderer.order(pts);
  // The lights move a little (the aircraft moved): the old order is nearly right.
  std::mt19937 rng(9);
  std::normal_distribution<double> jitter(0.0, 0.002);
  for (Deflection& d : pts) d.x += jitter(rng), d.y += jitter(rng);
  const OrderingResult fresh = orderer.order(pts);
  const OrderingResult seeded = orderer.order(pts, first.order);
  EXPECT_LT(seeded.improving_moves, fresh.improving_moves);
  EXPECT_LE(seeded.slew_s, 1.02 * fresh.slew_s);
}

// A frame loop: each field seeded by the last, the neighbour lists kept by id while the same
// lights come in; the order stays as good as a fresh one, and a changed light set or a mismatched
// id list is handled.
TEST(BeamOrdering, FrameLoopKeepsItsNeighbourLists) {
  const CalligraphicProjector proj = default_projector();
  const BeamOrderer orderer(proj);
  std::vector<Deflection> pts = random_points(800, 21);
  std::vector<std::uint32_t> ids(pts.size());
  std::iota(ids.begin(), ids.end(), 100u);
  std::vector<std::uint32_t> order = orderer.order(pts, {}, ids).order;
  std::mt19937 rng(2);
  std::normal_distribution<double> jitter(0.0, 0.001);
  for (int field = 0; field < 2 * BeamOrderer::kNeighbourListFields + 3; ++field) {
    for (Deflection& d : pts) d.x += jitter(rng), d.y += jitter(rng);
    const OrderingResult r = orderer.order(pts, order, ids);
    ASSERT_TRUE(is_permutation_of(r.order, pts.size()));
    order = r.order;
    if (field % 20 == 0) {
      const BeamOrderer fresh(proj);
      EXPECT_LE(r.slew_s, 1.03 * fresh.order(pts).slew_s) << "field " << field;
    }
  }
  // Another light set: the lists are found afresh (a stale list would index out of range).
  const std::vector<Deflection> fewer(pts.begin(), pts.begin() + 500);
  std::vector<std::uint32_t> fewer_ids(ids.begin(), ids.begin() + 500);
  EXPECT_TRUE(is_permutation_of(orderer.order(fewer, {}, fewer_ids).order, fewer.size()));
  EXPECT_THROW((void)orderer.order(fewer, {}, ids), std::invalid_argument);
}

TEST(BeamOrdering, SmallFieldsAndBadSeeds) {
  const CalligraphicProjector proj = default_projector();
  const BeamOrderer orderer(proj);
  for (int n = 0; n < 6; ++n) {
    const std::vector<Deflection> pts = random_points(n, 1);
    const OrderingResult r = orderer.order(pts);
    EXPECT_TRUE(is_permutation_of(r.order, pts.size())) << n;
  }
  // Two coincident points and points on a line: against the best of every order.
  const std::vector<Deflection> line{{0.5, 0.0}, {0.5, 0.0}, {-0.5, 0.0},
                                     {0.1, 0.0}, {0.9, 0.0}, {-0.9, 0.0}};
  const OrderingResult r = orderer.order(line);
  EXPECT_TRUE(is_permutation_of(r.order, line.size()));
  std::vector<std::uint32_t> perm(line.size());
  std::iota(perm.begin(), perm.end(), 0u);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, orderer.tour_slew_s(line, perm));
  } while (std::next_permutation(perm.begin(), perm.end()));
  EXPECT_LE(r.slew_s, 1.05 * best);
  const std::vector<std::uint32_t> dup{0, 0, 1, 2, 3, 4};
  EXPECT_THROW((void)orderer.order(line, dup), std::invalid_argument);
  const std::vector<Deflection> bad{{NAN, 0.0}};
  EXPECT_THROW((void)orderer.order(bad), std::invalid_argument);
}

}  // namespace
}  // namespace caligo::calligraphic
