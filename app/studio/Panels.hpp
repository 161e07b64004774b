// One function per panel, each in its own file. Panels read StudioApp's state and edit the
// document only through StudioApp::ws().applyEdit (validated, undoable); none holds shading logic.
#pragma once

namespace semshade::studio {

class StudioApp;

void drawViewportPanel(StudioApp& app);   ///< ViewportPanel.cpp: image, camera, paint, readout
void drawThresholdBar(StudioApp& app);    ///< ThresholdBar.cpp: level thresholds on a log axis
void drawHierarchyPanel(StudioApp& app);  ///< HierarchyPanel.cpp: compartments and their flags
void drawParametersPanel(StudioApp& app); ///< ParametersPanel.cpp: generated from parameterTable()
void drawInspectorPanel(StudioApp& app);  ///< InspectorPanel.cpp: buffer choice and pixel probe
void drawExportPanel(StudioApp& app);     ///< ExportPanel.cpp: PNG/EXR with chosen buffers
void drawPresetsPanel(StudioApp& app);    ///< PresetsPanel.cpp: list, load, save, revert
void drawTimingPanel(StudioApp& app);     ///< TimingPanel.cpp: per-pass device time, culled passes
void drawViewsPanel(StudioApp& app);      ///< ViewsPanel.cpp: camera bookmarks of the preset
void drawThumbnailsPanel(StudioApp& app); ///< InspectorPanel.cpp: every buffer as a thumbnail (Fig. 4)
void drawScenePanel(StudioApp& app);      ///< ScenePanel.cpp: open a scene file or a built-in

} // namespace semshade::studio
