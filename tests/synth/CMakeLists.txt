# owned by the synth work; filled in by it
