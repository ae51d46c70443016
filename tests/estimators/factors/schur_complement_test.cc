/// The block pivoted Cholesky factor of the prior (schur_complement.h): the rank of a
/// semi-definite matrix, R^T R = A, upper triangular in pivot order, pivots in block order
/// where the threshold allows, and round-off that stays bounded.
#include "estimators/factors/schur_complement.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "core/random.h"
#include "tests/testing/numeric_jacobian.h"

namespace viomc::estimators::factors {
namespace {

using testing::MatricesNear;

Eigen::MatrixXd RandomMatrix(int rows, int cols, core::RandomStream* rng) {
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) M(i, j) = rng->Normal();
  }
  return M;
}

/// The checks every factor must pass: R^T R = A to a Cholesky backward error (a few n eps of the
/// largest entry; the rank decided with a clear gap), R(k, pivots[k]) > 0, and row k zero on
/// the pivot columns of the rows before it.
void ExpectFactorOf(const Eigen::MatrixXd& A, const BlockSquareRoot& root, int rank) {
  ASSERT_EQ(root.R.rows(), rank);
  ASSERT_EQ(root.pivots.size(), static_cast<size_t>(rank));
  EXPECT_TRUE(MatricesNear(root.R.transpose() * root.R, A, 1e-12 * A.cwiseAbs().maxCoeff()));
  int rows = 0;
  for (int count : root.block_rows) rows += count;
  EXPECT_EQ(rows, rank);
  for (int k = 0; k < rank; ++k) {
    EXPECT_GT(root.R(k, root.pivots[k]), 0.0);
    for (int i = 0; i < k; ++i) EXPECT_EQ(root.R(k, root.pivots[i]), 0.0) << k << " " << i;
  }
}

TEST(BlockPivotedCholesky, ASemiDefiniteMatrixGivesItsRankAndItself) {
  core::RandomStream rng(4);
  const std::vector<int> sizes = {6, 9, 3, 3, 6, 9, 3};
  int n = 0;
  for (int s : sizes) n += s;
  for (const double threshold : {1.0, 0.1}) {
    for (const int rank : {n, 25, 7}) {
      const Eigen::MatrixXd G = RandomMatrix(rank, n, &rng);
      const Eigen::MatrixXd A = G.transpose() * G;
      const BlockSquareRoot root =
          BlockPivotedCholesky(A, sizes, 1e-10 * A.diagonal().maxCoeff(), threshold);
      ExpectFactorOf(A, root, rank);
    }
  }
}

TEST(BlockPivotedCholesky, PivotsFollowTheBlocksUnlessABlockIsUnderTheThreshold) {
  // A well-conditioned A with a unit diagonal: with threshold 0.1 the pivots come block by
  // block, so the runs are the blocks in order, each of its full size.
  core::RandomStream rng(5);
  const std::vector<int> sizes = {6, 9, 3, 6};
  const Eigen::MatrixXd G = RandomMatrix(60, 24, &rng);
  Eigen::MatrixXd A = G.transpose() * G;
  const Eigen::VectorXd d = A.diagonal().cwiseSqrt().cwiseInverse();
  A = d.asDiagonal() * A * d.asDiagonal();
  const BlockSquareRoot in_order = BlockPivotedCholesky(A, sizes, 1e-10, 0.1);
  ExpectFactorOf(A, in_order, 24);
  EXPECT_EQ(in_order.blocks, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(in_order.block_rows, sizes);
  // The second block scaled to 1e-3 of the rest: under the threshold until the others are
  // done, so its pivots come last.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(24);
  scale.segment(6, 9).setConstant(std::sqrt(1e-3));
  const Eigen::MatrixXd B = scale.asDiagonal() * A * scale.asDiagonal();
  const BlockSquareRoot late = BlockPivotedCholesky(B, sizes, 1e-10, 0.1);
  ExpectFactorOf(B, late, 24);
  EXPECT_EQ(late.blocks, (std::vector<int>{0, 2, 3, 1}));
}

TEST(BlockPivotedCholesky, AMatrixOfRankFortyInSixtyKeepsItsNullSpace) {
  // As the smoother's priors: a Jacobi-scaled semi-definite matrix whose null space (20
  // directions) runs through every block, with an ill-conditioned range: the factor is exact,
  // and A N = 0 carries over to R N = 0 to round-off. (What the threshold guards against shows
  // on the smoother's own priors: with threshold 0, pivots strictly block by block, the
  // non-keyframe prior of SwfMarginalization.ANonKeyframesPriorIsTheMarginalOfTheBatchInformation
  // is off by 0.67 in scaled terms and other priors there are not finite.)
  core::RandomStream rng(6);
  const std::vector<int> sizes = {6, 9, 6, 9, 6, 9, 3, 3, 3, 3, 3};
  Eigen::MatrixXd G = RandomMatrix(40, 60, &rng);
  // An ill-conditioned range (directions known to 1e-2 .. 1e-5 of the rest), each spread over
  // all columns.
  for (int i = 28; i < 40; ++i) G.row(i) *= std::pow(10.0, -2.0 - (i - 28) / 4);
  Eigen::MatrixXd A = G.transpose() * G;
  const Eigen::VectorXd d = A.diagonal().cwiseSqrt().cwiseInverse();
  A = d.asDiagonal() * A * d.asDiagonal();
  const BlockSquareRoot root = BlockPivotedCholesky(A, sizes, 1e-10, 0.1);
  ExpectFactorOf(A, root, 40);
  const Eigen::MatrixXd Gs = G * d.asDiagonal();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Gs);
  const Eigen::MatrixXd N = lu.kernel();
  ASSERT_EQ(N.cols(), 20);
  EXPECT_LT((root.R * N).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(BlockPivotedCholesky, TheZeroMatrixHasNoRows) {
  const BlockSquareRoot root =
      BlockPivotedCholesky(Eigen::MatrixXd::Zero(5, 5), {3, 2}, 1e-10, 0.1);
  EXPECT_EQ(root.R.rows(), 0);
  EXPECT_TRUE(root.block_rows.empty());
}

}  // namespace
}  // namespace viomc::estimators::factors
