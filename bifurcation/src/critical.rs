//! Critical loads along the fundamental path (in progress).
