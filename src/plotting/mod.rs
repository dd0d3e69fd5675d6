//! Figures (PNG and SVG) of the analysis results, in the style of the thesis figures III-1 to III-11.
