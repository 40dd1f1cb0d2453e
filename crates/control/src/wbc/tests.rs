//! The controller on a synthetic body: a point mass on two massless feet.
