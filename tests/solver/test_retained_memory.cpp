// The allocator setting's point is measurable: a large block freed and
// allocated again costs page faults with glibc's defaults, none with it.
// Each test runs in a process of its own (gtest_discover_tests), so the
// second one sees glibc's defaults.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>

#include "coopmmr/solver/retained_memory.hpp"

namespace coopmmr::solver {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kOwnAllocator = true;  // AddressSanitizer's allocator ignores mallopt
#else
constexpr bool kOwnAllocator = false;
#endif

long MinorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Page faults of writing a freshly allocated block of 8 MB (2048 pages),
// far above glibc's default mmap threshold of 128 kB, the second time round.
long FaultsOfAReallocatedBlock() {
  constexpr std::size_t kBytes = std::size_t{8} << 20;
  long faults = 0;
  for (int round = 0; round < 2; ++round) {
    char* volatile block = static_cast<char*>(std::malloc(kBytes));
    const long before = MinorFaults();
    std::memset(block, round + 1, kBytes);
    faults = MinorFaults() - before;
    std::free(block);
  }
  return faults;
}

// Before the test below: the setting is process-wide and cannot be undone,
// so run in one process (the whole binary at once, as ctest does not) the
// defaults must be measured first.
TEST(RetainedMemory, WithGlibcsDefaultsTheSameBlockFaultsInAgain) {
  if (kOwnAllocator) GTEST_SKIP() << "the sanitizer's allocator is not glibc's";
  EXPECT_GT(FaultsOfAReallocatedBlock(), 1000);
}

TEST(RetainedMemory, AFreedLargeBlockIsReusedWithoutFaultingItInAgain) {
  if (kOwnAllocator) GTEST_SKIP() << "the sanitizer's allocator is not glibc's";
  ASSERT_TRUE(RetainFreedMemory());
  EXPECT_LT(FaultsOfAReallocatedBlock(), 64);
}

}  // namespace
}  // namespace coopmmr::solver
