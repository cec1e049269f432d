// Polygon tube against a brute-force slice on seeded random convex polyhedra of 4 to 60 faces.
//
// The brute force shares nothing with the implementation: it enumerates the polyhedron's
// vertices (every triple of planes), its edges (vertex pairs sharing two tight planes), cuts
// the edges with the normal plane and takes the 2-D convex hull of the cut points.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "cmpcc/geometry/polygon_tube.hpp"
#include "cmpcc/geometry/polyhedron.hpp"

namespace cmpcc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform in [0, 1) from the top 53 bits: the same sequence on every platform.
double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

Eigen::Vector3d unitVector(std::mt19937_64& rng) {
  const double z = 2.0 * uniform(rng) - 1.0;
  const double phi = 2.0 * kPi * uniform(rng);
  const double r = std::sqrt(1.0 - z * z);
  return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
}

// `faces` planes: a randomly rotated regular tetrahedron with inradius 2.5 (so the result is
// bounded) and faces - 4 random planes at distance 0.5..2 from the origin, so that the ball of
// radius 0.5 about the origin is inside.
Polyhedron randomPolyhedron(std::mt19937_64& rng, int faces) {
  Polyhedron::Normals normals(faces, 3);
  Eigen::VectorXd offsets(faces);
  const Eigen::Vector3d axis = unitVector(rng);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(2.0 * kPi * uniform(rng), axis).toRotationMatrix();
  const Eigen::Vector3d tetra[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (int k = 0; k < 4; ++k) {
    normals.row(k) = (rotation * tetra[k].normalized()).transpose();
    offsets(k) = 2.5;
  }
  for (int k = 4; k < faces; ++k) {
    normals.row(k) = unitVector(rng).transpose();
    offsets(k) = 0.5 + 1.5 * uniform(rng);
  }
  return Polyhedron(normals, offsets);
}

struct Vertex {
  Eigen::Vector3d x;
  std::vector<int> tight;
};

constexpr double kTight = 1e-9;

std::vector<Vertex> enumerateVertices(const Polyhedron& polyhedron) {
  const int n = static_cast<int>(polyhedron.faceCount());
  std::vector<Vertex> vertices;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Eigen::Matrix3d a;
        a.row(0) = polyhedron.normals().row(i);
        a.row(1) = polyhedron.normals().row(j);
        a.row(2) = polyhedron.normals().row(k);
        if (std::abs(a.determinant()) < 1e-6) {
          continue;
        }
        const Eigen::Vector3d rhs(polyhedron.offset(i), polyhedron.offset(j), polyhedron.offset(k));
        const Eigen::Vector3d x = a.fullPivLu().solve(rhs);
        if (polyhedron.signedDistance(x) > kTight) {
          continue;
        }
        bool merged = false;
        for (const Vertex& v : vertices) {
          merged = merged || (v.x - x).norm() < 1e-9;
        }
        if (merged) {
          continue;
        }
        Vertex vertex{x, {}};
        for (int f = 0; f < n; ++f) {
          if (std::abs(polyhedron.normal(f).dot(x) - polyhedron.offset(f)) <= kTight) {
            vertex.tight.push_back(f);
          }
        }
        vertices.push_back(vertex);
      }
    }
  }
  return vertices;
}

int sharedPlanes(const Vertex& a, const Vertex& b) {
  int shared = 0;
  for (const int f : a.tight) {
    shared += std::count(b.tight.begin(), b.tight.end(), f) > 0 ? 1 : 0;
  }
  return shared;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain, counter-clockwise, collinear points removed.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) {
    return points;
  }
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 1e-13) {
      --k;
    }
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 1e-13) {
      --k;
    }
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

double hullArea(const std::vector<Eigen::Vector2d>& hull) {
  double twice = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

// The slice as 3-D points on the plane, by brute force.
std::vector<Eigen::Vector3d> bruteForceSlice(const std::vector<Vertex>& vertices,
                                             const Eigen::Vector3d& p, const Eigen::Vector3d& tau) {
  std::vector<Eigen::Vector3d> cut;
  for (std::size_t a = 0; a < vertices.size(); ++a) {
    const double sa = tau.dot(vertices[a].x - p);
    if (std::abs(sa) <= 1e-13) {
      cut.push_back(vertices[a].x);
    }
    for (std::size_t b = a + 1; b < vertices.size(); ++b) {
      const double sb = tau.dot(vertices[b].x - p);
      if (((sa < -1e-13 && sb > 1e-13) || (sa > 1e-13 && sb < -1e-13)) &&
          sharedPlanes(vertices[a], vertices[b]) >= 2) {
        const double t = sa / (sa - sb);
        cut.push_back(vertices[a].x + t * (vertices[b].x - vertices[a].x));
      }
    }
  }
  return cut;
}

// A point inside: near the origin or anywhere (rejection sampling in the bounding box).
Eigen::Vector3d randomInside(std::mt19937_64& rng, const Polyhedron& polyhedron, bool deep) {
  const double range = deep ? 0.45 : 4.5;
  for (;;) {
    const Eigen::Vector3d q(range * (2 * uniform(rng) - 1), range * (2 * uniform(rng) - 1),
                            range * (2 * uniform(rng) - 1));
    if ((!deep || q.norm() < 0.45) && polyhedron.signedDistance(q) < -1e-6) {
      return q;
    }
  }
}

struct Stats {
  int slices = 0;
  int maxVertices = 0;
  int minVertices = 1000;
};

void checkAgainstBruteForce(const Polyhedron& polyhedron, const std::vector<Vertex>& vertices,
                            const Eigen::Vector3d& p, const Eigen::Vector3d& tangent,
                            std::mt19937_64& rng, Stats& stats) {
  PolygonTube tube;
  ASSERT_EQ(buildTube(polyhedron, p, tangent, tube), TubeStatus::ok);
  const Eigen::Vector3d tau = tangent.normalized();
  ASSERT_LT((tube.tangent - tau).norm(), 1e-15);
  ASSERT_LT((tube.e1.cross(tube.e2) - tau).norm(), 1e-15);

  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector3d& q : bruteForceSlice(vertices, p, tau)) {
    points.emplace_back(tube.e1.dot(q - p), tube.e2.dot(q - p));
  }
  const std::vector<Eigen::Vector2d> hull = convexHull(points);
  ASSERT_GE(hull.size(), 3u);
  const int k = tube.rowCount();
  ASSERT_EQ(static_cast<int>(hull.size()), k);
  EXPECT_NEAR(tube.area, hullArea(hull), 1e-9);

  // Vertex sets agree one to one.
  std::vector<int> match(k, -1);
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector2d v(tube.vertices2(i, 0), tube.vertices2(i, 1));
    for (std::size_t h = 0; h < hull.size(); ++h) {
      if ((hull[h] - v).norm() < 1e-9) {
        EXPECT_EQ(match[i], -1);
        match[i] = static_cast<int>(h);
      }
    }
    ASSERT_GE(match[i], 0) << "tube vertex " << v.transpose() << " not in the brute force";
    EXPECT_LT((tube.vertices.row(i).transpose() - (p + v.x() * tube.e1 + v.y() * tube.e2)).norm(),
              1e-12);
  }

  // Row i holds at every brute-force vertex, with equality at exactly vertices i and i+1.
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector3d row = tube.C.row(i).transpose();
    EXPECT_NEAR(row.norm(), 1.0, 1e-14);
    EXPECT_NEAR(row.dot(tau), 0.0, 1e-14);
    const int face = tube.faces(i);
    const Eigen::Vector3d n = polyhedron.normal(face);
    const Eigen::Vector3d m = n - n.dot(tau) * tau;
    EXPECT_LT((row - m.normalized()).norm(), 1e-12);
    EXPECT_NEAR(tube.b(i), (polyhedron.offset(face) - n.dot(tau) * tau.dot(p)) / m.norm(), 1e-12);
    int tight = 0;
    for (std::size_t h = 0; h < hull.size(); ++h) {
      const Eigen::Vector3d q = p + hull[h].x() * tube.e1 + hull[h].y() * tube.e2;
      const double slack = tube.b(i) - row.dot(q);
      EXPECT_GT(slack, -1e-9);
      if (std::abs(slack) <= 1e-9) {
        ++tight;
        EXPECT_TRUE(static_cast<int>(h) == match[i] || static_cast<int>(h) == match[(i + 1) % k])
            << "row " << i << " tight at a vertex that is not its endpoint";
      }
    }
    EXPECT_EQ(tight, 2) << "row " << i;
  }

  // On the normal plane the tube and the polyhedron are the same set; off the plane the tube
  // is the prism over the slice, so it contains every point whose projection is in the slice,
  // in particular the points of the polyhedron within the slice's inradius about p.
  double radius = 1e9;
  for (int i = 0; i < k; ++i) {
    radius = std::min(radius, tube.b(i) - tube.C.row(i).dot(p));
  }
  ASSERT_GT(radius, -1e-12);
  for (int trial = 0; trial < 40; ++trial) {
    const double angle = 2.0 * kPi * uniform(rng);
    const double r = 3.0 * uniform(rng);
    const Eigen::Vector3d q = p + r * (std::cos(angle) * tube.e1 + std::sin(angle) * tube.e2);
    const double tubeMargin = (tube.C * q - tube.b).maxCoeff();
    const double polyMargin = polyhedron.signedDistance(q);
    if (polyMargin < -1e-9) {
      EXPECT_LT(tubeMargin, 0.0);
    } else if (polyMargin > 1e-9) {
      EXPECT_GT(tubeMargin, 0.0);
    }
    const Eigen::Vector3d near = p + 0.999 * std::max(radius, 0.0) * unitVector(rng);
    if (polyhedron.signedDistance(near) <= 0.0) {
      EXPECT_LE((tube.C * near - tube.b).maxCoeff(), 1e-12);
    }
    EXPECT_LE((tube.C * (q + (4 * uniform(rng) - 2) * tau) - tube.b).maxCoeff(),
              std::max(tubeMargin, 0.0) + 1e-12);
  }
  ++stats.slices;
  stats.maxVertices = std::max(stats.maxVertices, k);
  stats.minVertices = std::min(stats.minVertices, k);
}

TEST(PolygonTubeRandom, MatchesBruteForceSlices) {
  std::mt19937_64 rng(0x7475626553ULL);
  Stats stats;
  for (int polytope = 0; polytope < 171; ++polytope) {
    const int faces = 4 + polytope % 57;
    const Polyhedron polyhedron = randomPolyhedron(rng, faces);
    const std::vector<Vertex> vertices = enumerateVertices(polyhedron);
    ASSERT_GE(vertices.size(), 4u);
    for (int sample = 0; sample < 8; ++sample) {
      const Eigen::Vector3d p = randomInside(rng, polyhedron, sample % 2 == 0);
      // Random directions of random length, and some exactly along a face normal (that face
      // is then parallel to the plane and gives no row).
      Eigen::Vector3d tangent = (0.01 + 10.0 * uniform(rng)) * unitVector(rng);
      if (sample == 7) {
        tangent = polyhedron.normal(static_cast<Eigen::Index>(rng() % faces));
      }
      SCOPED_TRACE(::testing::Message()
                   << "polytope " << polytope << " faces " << faces << " sample " << sample);
      checkAgainstBruteForce(polyhedron, vertices, p, tangent, rng, stats);
      if (::testing::Test::HasFatalFailure()) {
        return;
      }
    }
  }
  EXPECT_EQ(stats.slices, 171 * 8);
  // The sample covers small and large slices.
  EXPECT_LE(stats.minVertices, 4);
  EXPECT_GE(stats.maxVertices, 12);
}

TEST(PolygonTubeRandom, PointsOnAFaceOfRandomPolyhedra) {
  // p projected onto a random face: that face's row has zero slack, the slice still matches.
  std::mt19937_64 rng(0x6661636573ULL);
  Stats stats;
  for (int polytope = 0; polytope < 40; ++polytope) {
    const int faces = 6 + polytope % 30;
    const Polyhedron polyhedron = randomPolyhedron(rng, faces);
    const std::vector<Vertex> vertices = enumerateVertices(polyhedron);
    for (int sample = 0; sample < 4; ++sample) {
      const Eigen::Vector3d inside = randomInside(rng, polyhedron, true);
      // Walk from an interior point along a random direction to the boundary.
      const Eigen::Vector3d direction = unitVector(rng);
      double step = 1e9;
      int hit = -1;
      for (int f = 0; f < faces; ++f) {
        const double rate = polyhedron.normal(f).dot(direction);
        if (rate > 1e-12) {
          const double s = (polyhedron.offset(f) - polyhedron.normal(f).dot(inside)) / rate;
          if (s < step) {
            step = s;
            hit = f;
          }
        }
      }
      ASSERT_GE(hit, 0);
      const Eigen::Vector3d p = inside + step * direction;
      ASSERT_LE(std::abs(polyhedron.signedDistance(p)), 1e-12);
      // A tangent within the face keeps the slice a proper polygon through p.
      Eigen::Vector3d tangent = unitVector(rng);
      tangent -= tangent.dot(polyhedron.normal(hit)) * polyhedron.normal(hit);
      SCOPED_TRACE(::testing::Message() << "polytope " << polytope << " sample " << sample);
      checkAgainstBruteForce(polyhedron, vertices, p, tangent, rng, stats);
      if (::testing::Test::HasFatalFailure()) {
        return;
      }
      PolygonTube tube;
      ASSERT_EQ(buildTube(polyhedron, p, tangent, tube), TubeStatus::ok);
      double minSlack = 1e9;
      for (int i = 0; i < tube.rowCount(); ++i) {
        minSlack = std::min(minSlack, tube.b(i) - tube.C.row(i).dot(p));
      }
      EXPECT_NEAR(minSlack, 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace cmpcc
