#pragma once
// Where the tests find the clone, ../shared and the fayin binary. The paths are compiled into one source
// (paths.cpp) rather than into every test, so the test objects do not depend on the clone's folder and a
// compiler cache shares them between clones.
#include <string>

namespace fayin::testing {

const std::string& source_dir();    // the project root
const std::string& shared_dir();    // ../shared beside it (may be absent)
const std::string& fayin_binary();  // build/<preset>/fayin
// A folder of this build (the fayin binary's) for files its tests share, such as a store of cached head weights:
// unlike ::testing::TempDir(), not shared with the tests of another clone or worktree on the same machine.
std::string build_scratch_dir();

}  // namespace fayin::testing
