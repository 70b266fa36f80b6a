"""What the step loop calls: compiled restraint and muscle callbacks, their registry, locking.

No file I/O and no OpenSim here."""
