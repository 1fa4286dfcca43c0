"""Small helpers the four packages share, so none borrows another's: atomic file writes
(`common.files`) and compiling a C file into a cached shared library (`common.cbuild`)."""
