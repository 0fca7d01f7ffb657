# owned by the speech work; filled in by it
