# owned by the cli work; filled in by it
