# owned by the text work; filled in by it
