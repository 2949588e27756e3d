#pragma once
// The import worker: `atelier-bin import-worker`, started by ImporterPool. A single-threaded
// loop on its standard input and output: for each request it forks a child that enters the
// sandbox, imports the model and writes the scene blob back; the worker reports the child's
// result, or how it died.
namespace atelier::engine {

// Serves requests until standard input closes; returns the exit status.
int runImportWorker();

}  // namespace atelier::engine
