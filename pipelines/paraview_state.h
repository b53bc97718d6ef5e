#pragma once
/// The ParaView state of a run: one Python state file, DIR/paraview_state.py, that opens the
/// FEM fields and the particle series of every stage of the run together (File > Load State
/// in ParaView, or `pvpython DIR/paraview_state.py`).
///
/// Why a Python state and not an XML .pvsm: a .pvsm lists every property of every proxy of the
/// ParaView version that wrote it, and a hand-written one that leaves properties out is read
/// differently by other versions. A Python state names only the readers and the displays, and
/// ParaView reads it with the same Load State dialog.

#include <string>
#include <vector>

namespace geohazard::pipelines {

/// One data set of the state: its file relative to the run's directory, the name it shows in
/// the pipeline browser, the point array it is coloured by (empty: ParaView's default) and whether
/// it is drawn as points (particles) or as a surface (the FEM mesh).
struct StateSource {
  std::string file;
  std::string name;
  std::string colour_by;
  bool points = false;
  bool visible = true;
  /// Colour range [0, range_max] (e.g. the run's peak speed, so that every frame shares one
  /// scale); 0: the range of the first frame.
  double range_max = 0;
};

/// The text of the state file for the run in dir (its absolute path is written into the file,
/// with a fallback to the file's own folder when the run has been moved).
std::string paraview_state(const std::string& dir, const std::string& scene,
                           const std::vector<StateSource>& sources);

}  // namespace geohazard::pipelines
