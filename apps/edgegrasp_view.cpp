#include <edgegrasp/cli/cli.h>

int
main(int argc, char** argv)
{
  return edgegrasp::cli::runView(argc, argv);
}
