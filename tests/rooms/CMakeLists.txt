# The room hub as plain logic: a fake clock and fake connections, no sockets.
fayin_add_test(rooms_tests SOURCES room_hub_test.cpp room_state_test.cpp LIBS fayin_rooms nlohmann_json::nlohmann_json)
