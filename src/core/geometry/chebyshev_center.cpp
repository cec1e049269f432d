#include "cmpcc/geometry/chebyshev_center.hpp"

namespace cmpcc {

namespace {

ChebyshevBall solveChebyshev(const Polyhedron::Normals& normals, const Eigen::VectorXd& offsets) {
  ChebyshevBall ball;
  if (normals.rows() == 0) {
    ball.status = LpStatus::unbounded;
    return ball;
  }
  Eigen::MatrixXd A(normals.rows(), 4);
  A.leftCols(3) = normals;
  A.col(3).setOnes();
  const Eigen::Vector4d objective(0.0, 0.0, 0.0, 1.0);
  const LpResult lp = maximizeLinear(A, offsets, objective);
  ball.status = lp.status;
  if (lp.status == LpStatus::optimal) {
    ball.center = lp.x.head<3>();
    ball.radius = lp.x(3);
    ball.touching_faces = lp.active;
  }
  return ball;
}

}  // namespace

ChebyshevBall chebyshevCenter(const Polyhedron& polyhedron) {
  return solveChebyshev(polyhedron.normals(), polyhedron.offsets());
}

ChebyshevBall chebyshevCenterOfIntersection(const Polyhedron& a, const Polyhedron& b) {
  Polyhedron::Normals normals(a.faceCount() + b.faceCount(), 3);
  normals << a.normals(), b.normals();
  Eigen::VectorXd offsets(normals.rows());
  offsets << a.offsets(), b.offsets();
  return solveChebyshev(normals, offsets);
}

}  // namespace cmpcc
