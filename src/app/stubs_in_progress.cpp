// Temporary: entry points whose implementation is being written.
#include <cstdio>
#include "app/commands.hpp"
namespace linkfem {
int run_deck_command(int, char**) { std::fprintf(stderr, "not yet\n"); return 1; }
int pack_command(int, char**) { std::fprintf(stderr, "not yet\n"); return 1; }
int list_command(int, char**) { std::fprintf(stderr, "not yet\n"); return 1; }
}  // namespace linkfem
