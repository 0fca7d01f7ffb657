# synthesis benchmarks: filled in with the synth work
