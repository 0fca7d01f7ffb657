# owned by the store work; filled in by it
