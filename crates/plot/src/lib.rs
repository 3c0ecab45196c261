//! rodwear-plot: small dependency-free SVG plots (line plots, depth plots, heat maps) with
//! titles, labelled axes and units. API CONTRACT; implementation in progress.
