// Seeded random cones and positive systems: LP pruning and LP membership checked against each other and
// against independent geometry (angles in R²₊, convex hulls on the simplex of R³₊), and the spectral verdicts
// checked against the LP searches.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "positive/cone.h"
#include "positive/reachability.h"
#include "positive/targets.h"

namespace bagflow::positive {
namespace {

class Random {
 public:
  explicit Random(unsigned seed) : gen_(seed) {}
  double Uniform() { return std::uniform_real_distribution<double>(0.0, 1.0)(gen_); }
  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  /// Entries uniform in (0, 1), each zero with probability `zero_probability`.
  Eigen::MatrixXd Positive(int rows, int cols, double zero_probability) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) m(i, j) = Uniform() < zero_probability ? 0.0 : Uniform();
    }
    return m;
  }

 private:
  std::mt19937 gen_;
};

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

/// Indices of the vertices of the convex hull of `points` (Andrew's monotone chain, collinear points
/// dropped).
std::vector<int> HullVertices(const std::vector<Eigen::Vector2d>& points) {
  std::vector<int> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return points[i].x() < points[j].x() || (points[i].x() == points[j].x() && points[i].y() < points[j].y());
  });
  std::vector<int> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = hull.size();
    for (int i : order) {
      while (hull.size() >= start + 2 &&
             Cross(points[hull[hull.size() - 2]], points[hull.back()], points[i]) <= 0) {
        hull.pop_back();
      }
      hull.push_back(i);
    }
    hull.pop_back();
    std::reverse(order.begin(), order.end());
  }
  std::sort(hull.begin(), hull.end());
  return hull;
}

/// Signed distance-like margin of q inside the convex polygon with vertices `hull` (> 0 inside).
double InsideMargin(const std::vector<Eigen::Vector2d>& points, std::vector<int> hull,
                    const Eigen::Vector2d& q) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int i : hull) centre += points[i] / hull.size();
  std::sort(hull.begin(), hull.end(), [&](int i, int j) {
    return std::atan2((points[i] - centre).y(), (points[i] - centre).x()) <
           std::atan2((points[j] - centre).y(), (points[j] - centre).x());
  });
  double margin = 1e300;
  for (std::size_t e = 0; e < hull.size(); ++e) {
    const Eigen::Vector2d& a = points[hull[e]];
    const Eigen::Vector2d& b = points[hull[(e + 1) % hull.size()]];
    margin = std::min(margin, Cross(a, b, q) / (b - a).norm());
  }
  return margin;
}

TEST(RandomCones, ExtremeRaysInTheQuadrantAreTheSmallestAndLargestAngles) {
  Random rng(20220101);
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::MatrixXd m = rng.Positive(2, rng.Int(2, 8), 0.0);
    if (trial % 3 == 0) m.col(m.cols() - 1) = 2.5 * m.col(rng.Int(0, static_cast<int>(m.cols()) - 2));
    std::vector<double> angle(m.cols());
    for (int j = 0; j < m.cols(); ++j) angle[j] = std::atan2(m(1, j), m(0, j));
    // The cone is the angular interval [min, max]; of parallel columns pruning keeps the first.
    const auto first_at = [&](double target) {
      for (int j = 0; j < m.cols(); ++j) {
        if (std::abs(angle[j] - target) < 1e-12) return j;
      }
      return -1;
    };
    std::vector<int> expected{first_at(*std::min_element(angle.begin(), angle.end())),
                              first_at(*std::max_element(angle.begin(), angle.end()))};
    std::sort(expected.begin(), expected.end());
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    EXPECT_EQ(ExtremeGeneratorIndices(m, ConeLpOptions{}), expected) << "trial " << trial << "\n" << m;
  }
}

TEST(RandomCones, ExtremeRaysAndMembershipInR3MatchTheConvexHullOnTheSimplex) {
  Random rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::MatrixXd m = rng.Positive(3, rng.Int(3, 10), 0.0);
    // Rays of R³₊ ↔ points of the simplex x₁ + x₂ + x₃ = 1, drawn in the (x₁, x₂) plane (an affine
    // bijection).
    std::vector<Eigen::Vector2d> points;
    for (int j = 0; j < m.cols(); ++j) points.push_back(m.col(j).head<2>() / m.col(j).sum());
    const std::vector<int> hull = HullVertices(points);
    EXPECT_EQ(ExtremeGeneratorIndices(m, ConeLpOptions{}), hull) << "trial " << trial;
    for (int s = 0; s < 10; ++s) {
      const Eigen::Vector3d p = rng.Positive(3, 1, 0.0).col(0);
      const double margin = InsideMargin(points, hull, p.head<2>() / p.sum());
      if (std::abs(margin) < 1e-6) continue;  // too close to the boundary to call either way
      const ConeCombination c = FindConeCombination(m, p, ConeLpOptions{});
      ASSERT_TRUE(c.lp_ok);
      EXPECT_EQ(c.member, margin > 0) << "trial " << trial << " margin " << margin;
      if (c.member) {
        EXPECT_LT((m * c.coefficients - p).norm() / p.norm(), 1e-9);
      }
    }
  }
}

TEST(RandomSystems, PruningAndMembershipAgreeOnReachableCones) {
  Random rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = rng.Int(2, 5);
    const Eigen::MatrixXd a = rng.Positive(n, n, 0.4);
    Eigen::VectorXd b = rng.Positive(n, 1, 0.5).col(0);
    if (b.maxCoeff() == 0.0) b[0] = 1.0;
    const int k = rng.Int(2, 8);
    const Eigen::MatrixXd m = ComputeKrylovSequence(a, b, k).Conmat(k);
    const std::vector<int> extreme = ExtremeGeneratorIndices(m, ConeLpOptions{});
    Eigen::MatrixXd m_e(n, extreme.size());
    for (std::size_t e = 0; e < extreme.size(); ++e) m_e.col(e) = m.col(extreme[e]);
    for (int j = 0; j < k; ++j) {
      const bool kept = std::find(extreme.begin(), extreme.end(), j) != extreme.end();
      if (kept) {
        Eigen::MatrixXd others(n, 0);
        for (int e : extreme) {
          if (e == j) continue;
          others.conservativeResize(n, others.cols() + 1);
          others.col(others.cols() - 1) = m.col(e);
        }
        EXPECT_FALSE(FindConeCombination(others, m.col(j), ConeLpOptions{}).member)
            << "trial " << trial << ": extreme A^" << j << " b lies in the cone of the other extreme rays";
      } else {
        EXPECT_TRUE(FindConeCombination(m_e, m.col(j), ConeLpOptions{}).member)
            << "trial " << trial << ": pruned A^" << j << " b is outside the cone of the extreme rays";
      }
    }
    // Random points of Reachset_k are members of the pruned cone, with a certificate.
    for (int s = 0; s < 3; ++s) {
      const Eigen::VectorXd p = m * rng.Positive(k, 1, 0.3).col(0);
      const ConeCombination c = FindConeCombination(m_e, p, ConeLpOptions{});
      EXPECT_TRUE(c.member) << "trial " << trial;
      if (c.member) {
        EXPECT_LT((m_e * c.coefficients - p).norm() / std::max(p.norm(), 1e-300), 1e-8);
      }
    }
  }
}

TEST(RandomSystems, TargetsInReachsetKAreReachedByTheirInputSequences) {
  Random rng(3);
  for (int trial = 0; trial < 15; ++trial) {
    const int n = rng.Int(2, 4);
    const Eigen::MatrixXd a = rng.Positive(n, n, 0.3);
    const Eigen::VectorXd b = rng.Positive(n, 1, 0.0).col(0);
    ReachabilityOptions options;
    options.max_steps = 12;
    const ReachabilityReport r = AnalyzeReachability(a, b, options);
    const int k = rng.Int(1, 5);
    const Eigen::VectorXd p = ComputeKrylovSequence(a, b, k).Conmat(k) * rng.Positive(k, 1, 0.0).col(0);
    const TargetReport t = AnalyzeTargets(a, b, r, p, TargetKind::kCone);
    ASSERT_TRUE(t.targets[0].reachable) << "trial " << trial;
    EXPECT_LE(t.targets[0].min_steps, k);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int s = 0; s < t.targets[0].inputs.size(); ++s) x = a * x + b * t.targets[0].inputs[s];
    EXPECT_LT((x - p).norm() / p.norm(), 1e-7) << "trial " << trial;
    EXPECT_GE(t.targets[0].inputs.minCoeff(), 0.0);
  }
}

TEST(RandomSystems, EveryPolyhedralVerdictIsConfirmedByTheVertexNumberSearch) {
  // Thms 5.13, 5.15 and 5.26 say "polyhedral" only when a vertex number exists; the LP must find it (within
  // the bound) — an independent check of the theorems, of Thm 5.13's (c) ⇒ (a) in particular.
  Random rng(7);
  int finite_confirmed = 0, infinite_confirmed = 0, thm513_only = 0, resolution_limited = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 2 + trial % 3;
    const Eigen::MatrixXd a = rng.Positive(n, n, 0.4);
    Eigen::VectorXd b = rng.Positive(n, 1, 0.5).col(0);
    if (b.maxCoeff() == 0.0) b[0] = 1.0;
    ReachabilityOptions options;
    options.max_steps = 40;
    const ReachabilityReport r = AnalyzeReachability(a, b, options);
    if (r.finite.polyhedrality == Polyhedrality::kPolyhedral) {
      EXPECT_TRUE(r.finite.vertex_number) << "trial " << trial << ": " << r.finite.decided_by;
      finite_confirmed += r.finite.vertex_number.has_value();
    }
    if (r.cyclic.irreducible && r.infinite.polyhedrality == Polyhedrality::kPolyhedral) {
      EXPECT_TRUE(r.infinite.vertex_number) << "trial " << trial << ": " << r.infinite.decided_by;
      infinite_confirmed += r.infinite.vertex_number.has_value();
      thm513_only += r.finite.polyhedrality == Polyhedrality::kNotPolyhedral;
    }
    // A vertex number found where A^k b is within ~1e4·membership_tol of its limit direction is flagged as
    // resolution-limited (docs/reachability.md); any other warning is a disagreement.
    for (const std::string& warning : r.warnings) {
      if (warning.find("at the LP's resolution") != std::string::npos) {
        ++resolution_limited;
      } else {
        ADD_FAILURE() << "trial " << trial << ": " << warning;
      }
    }
  }
  EXPECT_LT(resolution_limited, 12) << "resolution-limited vertex numbers should be rare";
  EXPECT_GT(finite_confirmed, 30);
  EXPECT_GT(infinite_confirmed, 30);
  EXPECT_GT(thm513_only, 5) << "cases where only Reachset_inf is polyhedral (Thm 5.13 without Thm 5.15)";
}

}  // namespace
}  // namespace bagflow::positive
