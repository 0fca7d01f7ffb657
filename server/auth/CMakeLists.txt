# Accounts and access: roles, argon2id passwords, sessions, child codes, sign-in rate limits and the audit log
# (docs/accounts.md). Only this library sees libsodium; its public headers include neither it nor Beast.
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET GLOBAL libsodium)
add_library(fayin_auth STATIC
  role.cpp
  random.cpp
  password.cpp
  token.cpp
  token_key.cpp
  child_code.cpp
  accounts.cpp
  login.cpp
  sessions.cpp
  audit.cpp
  failure_limiter.cpp)
target_include_directories(fayin_auth PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_auth PUBLIC fayin_store PRIVATE fayin_text PkgConfig::SODIUM)
