// The cell-linked list finds exactly the pairs a brute-force search finds.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "crushband/sph/neighbour_search.hpp"

template <int dim>
void compare_with_brute_force(int n, double radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  Eigen::Matrix<double, dim, Eigen::Dynamic> x(dim, n);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) x(d, i) = u(rng);
  crushband::sph::CellList<dim> cells;
  cells.build(x, radius);
  for (int i = 0; i < n; ++i) {
    std::set<int> found, expected;
    cells.for_each_neighbour(x, i, [&](int j) { EXPECT_TRUE(found.insert(j).second) << "pair listed twice"; });
    for (int j = 0; j < n; ++j)
      if (j != i && (x.col(i) - x.col(j)).norm() < radius) expected.insert(j);
    ASSERT_EQ(found, expected) << "particle " << i;
  }
}

TEST(NeighbourSearch, MatchesBruteForce2D) { compare_with_brute_force<2>(1500, 0.15, 7); }
TEST(NeighbourSearch, MatchesBruteForce3D) { compare_with_brute_force<3>(1500, 0.3, 11); }
TEST(NeighbourSearch, RadiusLargerThanTheDomain) { compare_with_brute_force<2>(200, 10.0, 3); }
