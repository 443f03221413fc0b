#pragma once
// SIGINT and SIGTERM as a request to end a live run cleanly (its summary and plot still written)
// rather than a kill. Installed without SA_RESTART, so they also wake a blocked read().
namespace dss::tools {

void catch_interrupts();
bool interrupted();

}  // namespace dss::tools
