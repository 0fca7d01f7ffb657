fayin_add_test(auth_tests
  SOURCES password_test.cpp token_test.cpp accounts_test.cpp login_test.cpp session_test.cpp child_code_test.cpp
          audit_test.cpp migration_test.cpp user_cli_test.cpp
  LIBS fayin_auth fayin_store SQLite::SQLite3 PkgConfig::SODIUM)
# The token key is process-wide once set: its test runs in an executable of its own.
fayin_add_test(token_key_tests SOURCES token_key_test.cpp LIBS fayin_auth)
