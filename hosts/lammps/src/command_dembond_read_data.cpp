#include "command_dembond_read_data.h"

#include "atom.h"
#include "bond_dembond.h"
#include "comm.h"
#include "error.h"
#include "fix_dembond_history.h"
#include "force.h"
#include "input.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <mpi.h>
#include <sstream>
#include <string>
#include <vector>
#include <algorithm>

using namespace LAMMPS_NS;

static std::string trimmed(const std::string &s)
{
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

/* Copy FILE without its DembondHistory section to `main` and return the section's lines in
   `section`. Returns whether FILE has the section. Rank 0 only. */
static bool split(const std::string &path, const std::string &main, std::vector<std::string> &section)
{
  std::ifstream in(path);
  if (!in) return false;
  std::ofstream m(main);
  std::string line;
  bool found = false;
  int mode = 0;    // 0: main, 1: section keyword seen, 2: section lines
  while (std::getline(in, line)) {
    const std::string t = trimmed(line.substr(0, line.find('#')));
    if (mode == 0 && t == FixDembondHistory::SECTION) {
      found = true;
      mode = 1;
      continue;
    }
    if (mode == 1 && t.empty()) continue;
    if (mode >= 1) {
      if (t.empty()) {
        mode = 0;    // the section ends at the first blank line after its lines
        continue;
      }
      mode = 2;
      section.push_back(line);
      continue;
    }
    m << line << "\n";
  }
  return found;
}

/* Hand the section's lines to the fix in chunks, from rank 0 to every rank. The lines are read
   here rather than by read_data, whose lines are limited to 255 characters. */
static void scatter(LAMMPS *lmp, FixDembondHistory *h, const std::vector<std::string> &section)
{
  constexpr int CHUNK = 1024;
  bigint total = (bigint) section.size();
  MPI_Bcast(&total, 1, MPI_LMP_BIGINT, 0, lmp->world);
  std::string buf;
  char keyword[] = "DembondHistory";
  for (bigint start = 0; start < total; start += CHUNK) {
    const int n = (int) std::min<bigint>(CHUNK, total - start);
    if (lmp->comm->me == 0) {
      buf.clear();
      for (int k = 0; k < n; k++) buf += section[start + k] + "\n";
    }
    bigint size = (bigint) buf.size();
    MPI_Bcast(&size, 1, MPI_LMP_BIGINT, 0, lmp->world);
    buf.resize(size);
    MPI_Bcast(&buf[0], (int) size, MPI_CHAR, 0, lmp->world);
    std::vector<char> text(buf.begin(), buf.end());
    text.push_back('\0');
    h->read_data_section(keyword, n, text.data(), 0);
  }
}

void DembondReadData::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "Illegal dembond/read_data command: FILE [read_data keywords]");
  const std::string path = arg[0];
  std::string keywords;
  for (int i = 1; i < narg; i++) {
    if (strcmp(arg[i], "add") == 0)
      error->all(FLERR, "dembond/read_data: the add keyword is not supported (the states are "
                        "matched to the atoms by their IDs in the file)");
    keywords += std::string(" ") + arg[i];
  }
  if (path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0)
    error->all(FLERR, "dembond/read_data: compressed data files are not supported: gunzip {}", path);
  const std::string main = path + ".dembond-main.tmp";
  std::vector<std::string> section;
  int head[2] = {0, 0};    // [FILE readable, has the section]
  if (comm->me == 0) {
    std::ifstream probe(path);
    head[0] = probe.good() ? 1 : 0;
    if (head[0]) head[1] = split(path, main, section) ? 1 : 0;
  }
  MPI_Bcast(head, 2, MPI_INT, 0, world);
  if (!head[0]) error->all(FLERR, "dembond/read_data: cannot open {}", path);

  BondDembond::data_states_expected = 0;
  BondDembond::reading_data_states = 1;
  input->one(fmt::format("read_data {}{}", main, keywords));
  BondDembond::reading_data_states = 0;
  auto bond = dynamic_cast<BondDembond *>(force->bond_match("dembond"));
  if (!bond) {
    if (comm->me == 0) std::remove(main.c_str());
    error->all(FLERR, "dembond/read_data needs bond_style dembond defined before it");
  }
  if (!head[1]) {
    if (comm->me == 0) std::remove(main.c_str());
    if (BondDembond::data_states_expected)
      error->all(FLERR, "dembond/read_data: the Bond Coeffs of {} say its bonds had states "
                        "(history {}), but the file has no {} section (written with write_data "
                        "nofix?): the states are lost; remove the history keywords to start the "
                        "bonds afresh", path, FixDembondHistory::SECTION, FixDembondHistory::SECTION);
    if (comm->me == 0) utils::logmesg(lmp, "dembond/read_data: {} has no bond states\n", path);
    return;
  }
  bond->ensure_history();
  bond->history->data_atoms_read = 0;
  scatter(lmp, bond->history, section);
  bigint local = bond->history->data_atoms_read, total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (total != atom->natoms)
    error->all(FLERR, "dembond/read_data: the {} section of {} set {} of the {} atoms",
               FixDembondHistory::SECTION, path, total, atom->natoms);
  if (comm->me == 0)
    utils::logmesg(lmp, "dembond/read_data: bond states of {} atoms from {}\n", total, path);
}
