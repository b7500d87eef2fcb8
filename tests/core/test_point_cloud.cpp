#include <catch2/catch.hpp>

#include "footing/core/image.hpp"
#include "footing/core/point_cloud.hpp"

TEST_CASE("point cloud refuses points beyond its capacity without reallocating") {
  footing::PointCloud cloud;
  cloud.reserve(2);
  const float* before = cloud.x_m.data();
  CHECK(cloud.push_back({.x_m = 1.0F, .range_m = 2.0F, .step_index = 7}));
  CHECK(cloud.push_back({.x_m = 3.0F}));
  CHECK_FALSE(cloud.push_back({.x_m = 5.0F}));
  CHECK(cloud.size() == 2);
  CHECK(cloud.x_m.data() == before);
  CHECK(cloud.at(0).range_m == 2.0F);
  CHECK(cloud.at(0).step_index == 7);
  cloud.clear();
  CHECK(cloud.empty());
  CHECK(cloud.capacity() == 2);
}

TEST_CASE("image rows are stride apart") {
  footing::ImageRgb8 img;
  img.resize(4, 3);
  CHECK(img.stride_bytes == 12);
  img.pixel(2, 1)[1] = 200;
  CHECK(img.data[12 + 6 + 1] == 200);
}
