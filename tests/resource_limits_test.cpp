// Resource limits: requests the machine cannot hold are refused up front, with the estimate.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "bsgen/core/error.hpp"
#include "bsgen/core/resource_limits.hpp"
#include "test_support.hpp"

namespace {

using bsgen::check_generate_resources;
using bsgen::OptionError;

std::string refusal(long long blocks, long long u, std::uint64_t file, std::uint64_t avail) {
  try {
    check_generate_resources(blocks, u, file, avail);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

TEST(ResourceLimits, EstimateIsLinearInTrianglesAndInputSize) {
  const auto a = check_generate_resources(100, 128, 1'000'000, 0);
  const auto b = check_generate_resources(200, 128, 1'000'000, 0);
  const auto c = check_generate_resources(100, 128, 2'000'000, 0);
  EXPECT_EQ(a.triangles, 12'800u);
  EXPECT_EQ(a.nodes, 100u * 9 * 9);
  EXPECT_EQ(b.bytes - a.bytes, 12'800u * bsgen::generate_bytes_per_triangle);
  EXPECT_EQ(c.bytes - a.bytes, 1'000'000u * bsgen::generate_bytes_per_input_byte);
  EXPECT_EQ(a.available_bytes, 0u);
}

TEST(ResourceLimits, RefusesWhatDoesNotFitWithTheEstimateAndTheLargestFittingBlockCount) {
  const std::uint64_t avail = 8'000'000'000; // 8 GB
  const auto ok = check_generate_resources(1000, 2048, 0, avail);
  EXPECT_LT(ok.bytes, avail);
  // 100 000 x 2048 = 204.8 M triangles: about 205 GB at 1 kB per triangle.
  const std::string msg = refusal(100'000, 2048, 0, avail);
  EXPECT_NE(msg.find("204800000 triangles"), std::string::npos) << msg;
  EXPECT_NE(msg.find("204.9 GB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("only 8.0 GB are available"), std::string::npos) << msg;
  // The suggested block count fits, one more block of this size does not (up to the integer division).
  const auto pos = msg.find("at most about --blocks ");
  ASSERT_NE(pos, std::string::npos) << msg;
  const long long fit = std::stoll(msg.substr(pos + 23));
  EXPECT_NO_THROW(check_generate_resources(fit, 2048, 0, avail));
  EXPECT_THROW(check_generate_resources(fit + 2, 2048, 0, avail), OptionError);
  // Not even one block: a smaller U is the advice.
  EXPECT_NE(refusal(1, 2048, 0, 1000).find("smaller --block-elements"), std::string::npos);
}

TEST(ResourceLimits, RefusesAbsurdValues) {
  EXPECT_NE(refusal(0, 128, 0, 0).find("--blocks must be at least 1"), std::string::npos);
  EXPECT_NE(refusal(10, 0, 0, 0).find("--block-elements must be at least 1"), std::string::npos);
  EXPECT_NE(refusal(10, bsgen::max_block_elements + 1, 0, 0).find("too large"), std::string::npos);
  // 2^31 - 1 blocks of 2^25 elements: the product needs 56 bits, still refused by the index limit, not overflowed.
  const std::string big = refusal(2'147'483'647, bsgen::max_block_elements, 0, 0);
  EXPECT_NE(big.find("32-bit"), std::string::npos) << big;
  EXPECT_NE(refusal(2'000'000, 2048, 0, 0).find("at most --blocks 1048575"), std::string::npos)
      << refusal(2'000'000, 2048, 0, 0);
  EXPECT_NO_THROW(check_generate_resources(1'000'000, 2048, 0, 0)); // 2.048e9 triangles: within int indices
}

TEST(ResourceLimits, AvailableMemoryIsReadFromTheSystem) {
  const std::uint64_t avail = bsgen::available_memory_bytes();
  EXPECT_GT(avail, 16u << 20) << "a test machine has more than 16 MB free";
  EXPECT_LT(avail, 1ull << 50);
}

TEST(ResourceLimits, GenerateRefusesAHugeRequestBeforeAnyWork) {
  bsgen::test::TempDir dir;
  const std::string mesh = (dir / "h.14").string(), out = (dir / "out").string();
  std::string log;
  ASSERT_EQ(bsgen::test::run_command(bsgen::test::cli_path() + " -q example harbour -o " + mesh, &log), 0) << log;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(bsgen::test::run_command(bsgen::test::cli_path() + " generate " + mesh +
                                         " --blocks 1000000 --block-elements 2048 -o " + out,
                                     &log),
            2);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(log.find("2048000000 triangles would need about"), std::string::npos) << log;
  EXPECT_NE(log.find("are available"), std::string::npos) << log;
  EXPECT_LT(seconds, 10.0) << "refused up front, not after loading and meshing";
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(bsgen::test::run_command(bsgen::test::cli_path() + " generate " + mesh +
                                         " --blocks 100 --block-elements 2000000000 -o " + out,
                                     &log),
            2);
  EXPECT_NE(log.find("too large"), std::string::npos) << log;
}

} // namespace
