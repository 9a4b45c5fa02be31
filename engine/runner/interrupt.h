#pragma once
// Ctrl-C / SIGTERM during a long run: the first signal asks the run to stop after the samples
// in progress (everything finished is flushed, the file stays valid and --resume continues);
// a second signal terminates at once (the file is still valid up to its last flush).

namespace buckle::study {

// Installs the handlers (idempotent) and clears the flag.
void install_interrupt_handler();
bool interrupt_requested();
void request_interrupt();  // for tests and the optimizer's stop rules

}  // namespace buckle::study
