# Crash safety: a real `fayin serve` killed (SIGKILL) while it writes therapy records, restarted on the same store
# (docs/reliability.md). FAYIN_CRASH_ROUNDS sets the rounds (25 by default), FAYIN_CRASH_SEED the kill times.
find_package(Boost 1.74 REQUIRED)
fayin_add_test(crash_safety_test SOURCES crash_safety_test.cpp
  LIBS SQLite::SQLite3 Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
