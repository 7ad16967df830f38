"""Design: self-aligning suggestions, joint rewrites, Reshetov's table and minimal constraints for simulators."""
