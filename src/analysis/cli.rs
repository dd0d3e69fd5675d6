//! Command-line entry points of `sablier analyze`, `sablier voronoi` and `sablier plot`.
