//! criterion benches of every method on the shared scenarios live in `benches/`.
