// RangeIndex finds exactly the points a loop over every point finds: random swarms of several
// densities, points exactly at the range and on cell borders, stacked points, non-finite and huge
// coordinates; each found once.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "allocation_counter.hpp"
#include "pigeon/range_index.hpp"
#include "test_support.hpp"

using namespace pigeon;

namespace {

// Every centre's neighbours from the index against the brute-force loop; returns the pairs found.
long long compare_with_every_pair(const std::vector<Vector3>& positions, double range) {
  const int count = static_cast<int>(positions.size());
  RangeIndex index(count, range);
  index.index(positions.data());
  std::vector<int> times_found(positions.size());
  long long pairs = 0;
  for (int centre = 0; centre < count; ++centre) {
    std::fill(times_found.begin(), times_found.end(), 0);
    index.for_each_within(centre, [&times_found](int point) { ++times_found[point]; });
    for (int point = 0; point < count; ++point) {
      const bool in_range = point != centre && (positions[point] - positions[centre]).squaredNorm() <= range * range;
      CHECK(times_found[point] == (in_range ? 1 : 0));
      pairs += times_found[point];
    }
  }
  return pairs;
}

}  // namespace

int main() {
  std::mt19937_64 generator(11);
  for (const double side : {5.0, 40.0, 300.0}) {
    std::uniform_real_distribution<double> coordinate(-side, side);
    std::vector<Vector3> positions(400);
    for (Vector3& position : positions)
      position = Vector3(coordinate(generator), coordinate(generator), coordinate(generator) * 0.1);
    const long long pairs = compare_with_every_pair(positions, 10.0);
    CHECK(pairs > 0);
  }

  // Exactly at the range, across cell borders, and on top of each other.
  std::vector<Vector3> borders;
  for (int k = -6; k <= 6; ++k) {
    borders.emplace_back(10.0 * k, 0.0, 0.0);
    borders.emplace_back(10.0 * k, 10.0, 0.0);
    borders.emplace_back(10.01 * k, -10.01 * k, 0.0);
    borders.emplace_back(std::nextafter(10.0 * k, 1e9), 0.0, 0.0);
    borders.emplace_back(0.0, 0.0, 10.0 * k);
  }
  borders.emplace_back(0.0, 0.0, 0.0);
  CHECK(compare_with_every_pair(borders, 10.0) > 0);

  // Non-finite and huge coordinates are tested against everyone, and never found by NaN.
  std::vector<Vector3> odd = {Vector3(0, 0, 0),
                              Vector3(3, 0, 0),
                              Vector3(std::nan(""), 0, 0),
                              Vector3(std::numeric_limits<double>::infinity(), 0, 0),
                              Vector3(1e300, 0, 0),
                              Vector3(1e300, 5, 0),
                              Vector3(-4e15, 2, 0),
                              Vector3(-4e15, 5, 0),
                              Vector3(0, 0, std::nan(""))};
  CHECK(compare_with_every_pair(odd, 10.0) == 2 * 3);  // (0, 1), (4, 5) and (6, 7), both ways

  // null indexes nothing; re-indexing follows the new positions; neither allocates.
  std::vector<Vector3> moving = {Vector3(0, 0, 0), Vector3(50, 0, 0)};
  RangeIndex index(2, 10.0);
  int found = 0;
  {
    pigeon_test::AllocationCountingScope scope;
    index.index(nullptr);
    index.for_each_within(0, [&found](int) { ++found; });
    index.index(moving.data());
    index.for_each_within(0, [&found](int) { ++found; });
    moving[1].x() = 9.0;
    index.index(moving.data());
    index.for_each_within(0, [&found](int) { ++found; });
    CHECK(scope.allocations() == 0);
  }
  CHECK(found == 1);
  return pigeon_test::test_exit_code();
}
