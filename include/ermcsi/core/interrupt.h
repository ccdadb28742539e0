// Cooperative Ctrl-C handling: a SIGINT handler only sets an atomic flag, and long-running
// loops (the tuner, later the simulator) poll it and stop cleanly, saving what they have.
#pragma once

namespace ermcsi {

/// Installs a SIGINT handler that sets the interrupt flag. The first Ctrl-C requests a clean
/// stop; the handler then restores the default action so a second Ctrl-C terminates at once.
/// Idempotent. Call it from a tool's main, never from library code.
void install_interrupt_handler();

/// True once Ctrl-C was pressed (or request_interrupt() was called). Async-signal-safe read.
bool interrupt_requested();

/// Sets the flag as if Ctrl-C had been pressed (tests, wall-time watchdogs).
void request_interrupt();

/// Clears the flag (tests; a tool that handles one interruption and carries on).
void clear_interrupt();

}  // namespace ermcsi
