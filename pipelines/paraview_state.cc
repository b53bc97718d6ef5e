#include "pipelines/paraview_state.h"

#include <filesystem>
#include <sstream>

namespace geohazard::pipelines {

namespace {
/// A Python string literal (the paths and names hold no quote a scene could not hold).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\\' || c == '\'') out += '\\';
    out += c;
  }
  return out + "'";
}
}  // namespace

std::string paraview_state(const std::string& dir, const std::string& scene,
                           const std::vector<StateSource>& sources) {
  std::ostringstream py;
  py << "# ParaView state of the geohazard run of scene " << scene
     << ": the FEM fields and the particle\n"
        "# series of every stage together. Open it with File > Load State in ParaView, or run\n"
        "# `pvpython paraview_state.py`. Written by `geohazard run`; the files are those of\n"
        "# run.json beside it.\n"
        "import os\n"
        "from paraview.simple import *\n\n"
        "run_dir = "
     << quoted(std::filesystem::absolute(dir).lexically_normal().string())
     << "\n"
        "try:  # a moved run: the folder of this file\n"
        "    here = os.path.dirname(os.path.abspath(__file__))\n"
        "    if os.path.isfile(os.path.join(here, 'run.json')):\n"
        "        run_dir = here\n"
        "except NameError:\n"
        "    pass\n\n"
        "view = GetActiveViewOrCreate('RenderView')\n"
        "view.InteractionMode = '2D'\n";
  for (const auto& s : sources) {
    const bool series = std::filesystem::path(s.file).extension() == ".pvd";
    py << "\nsource = " << (series ? "PVDReader" : "XMLPolyDataReader") << "(registrationName="
       << quoted(s.name) << ", FileName=os.path.join(run_dir, " << quoted(s.file) << "))\n"
       << "display = Show(source, view)\n";
    if (s.points)
      py << "display.SetRepresentationType('Points')\n"
            "display.PointSize = 3\n";
    if (!s.colour_by.empty())
      // deal.II writes its cell fields per patch vertex: every array is point data.
      py << "ColorBy(display, ('POINTS', " << quoted(s.colour_by) << "))\n";
    if (!s.colour_by.empty() && s.range_max > 0)
      py << "lut = GetColorTransferFunction(" << quoted(s.colour_by) << ")\n"
         << "lut.AutomaticRescaleRangeMode = 'Never'\n"
         << "lut.RescaleTransferFunction(0.0, " << s.range_max << ")\n";
    else if (!s.colour_by.empty())
      py << "display.RescaleTransferFunctionToDataRange(True, False)\n";
    if (!s.visible) py << "Hide(source, view)\n";
  }
  py << "\nanimation = GetAnimationScene()\n"
        "animation.UpdateAnimationUsingDataTimeSteps()\n"
        "view.ResetCamera()\n"
        "Render(view)\n";
  return py.str();
}

}  // namespace geohazard::pipelines
