-- Tele-rehab rooms (docs/rooms.md): a session a room's invite opened is room-scoped. It may use only what the
-- room page needs (its room, clips, heads, the library, the live channels, its own session); every other route
-- answers 403 room_session_only. Kept in the store so that such a session stays scoped even after a crash left
-- it behind (the rooms, in memory, are gone then).
ALTER TABLE sessions ADD COLUMN room_only INTEGER NOT NULL DEFAULT 0 CHECK (room_only IN (0, 1));
