// File browser: a directory listing filtered by the supported model extensions, an editable path,
// recent files. Double-click a directory to enter it, a file to open it. Paths stay as the user gave
// them (a relative directory lists relative paths), so a scripted screenshot shows no machine paths.
#include <imgui.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "core/document/model.h"
#include "ui/panels.h"

namespace fs = std::filesystem;

namespace prismcad::ui {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool accepted(const std::string& name, int filter) {
  std::string ext = lower(fs::path(name).extension().string());
  const auto& exts = supported_extensions();
  if (filter > 0) return ext == exts[size_t(filter - 1)];
  return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

void relist(FileBrowserState& b) {
  b.entries.clear();
  b.list_error.clear();
  b.listed_dir = b.dir;
  b.listed_filter = b.filter;
  std::error_code ec;
  fs::directory_iterator it(b.dir.empty() ? "." : b.dir, ec), end;
  if (ec) {
    b.list_error = b.dir + ": " + ec.message();
    return;
  }
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    bool dir = it->is_directory(ec);
    if (dir || accepted(name, b.filter)) b.entries.push_back({name, dir});
  }
  std::sort(b.entries.begin(), b.entries.end(), [](const auto& l, const auto& r) {
    return l.is_dir != r.is_dir ? l.is_dir : l.name < r.name;
  });
}

std::string join(const std::string& dir, const std::string& name) {
  if (dir.empty() || dir == ".") return name;
  return (fs::path(dir) / name).lexically_normal().string();
}

void set_dir(FileBrowserState& b, std::string dir) {
  b.dir = dir.empty() ? "." : std::move(dir);
  b.selected.clear();
  b.synced = false;
}

std::string parent_of(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.empty() || p == ".") return "..";
  if (p.filename() == "..") return (p / "..").string();
  fs::path parent = p.parent_path();
  return parent.empty() ? "." : parent.string();
}

}  // namespace

void file_browser_panel(const Document& doc, UiState& st, Commands& out) {
  FileBrowserState& b = st.browser;
  if (b.dir.empty()) {
    std::string start = st.options.start_dir;
    if (!doc.recent_files().empty()) start = fs::path(doc.recent_files().front()).parent_path().string();
    set_dir(b, start);
  }
  if (!b.synced) {
    std::snprintf(b.path_buf, sizeof b.path_buf, "%s", b.dir.c_str());
    b.synced = true;
  }
  if (b.listed_dir != b.dir || b.listed_filter != b.filter) relist(b);

  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f),
                          ImGuiCond_FirstUseEver, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(600, 440), ImGuiCond_FirstUseEver);
  bool open = true;
  if (ImGui::Begin("Open a model", &open)) {
    if (ImGui::Button("Up")) set_dir(b, parent_of(b.dir));
    ImGui::SameLine();
    if (ImGui::Button("Refresh")) b.listed_dir.clear();
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-200);
    if (ImGui::InputText("##path", b.path_buf, sizeof b.path_buf, ImGuiInputTextFlags_EnterReturnsTrue)) {
      std::error_code ec;
      if (fs::is_directory(b.path_buf, ec)) set_dir(b, b.path_buf);
      else out.push_back(cmd::Open{b.path_buf});
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    std::string preview = b.filter == 0 ? "All supported" : supported_extensions()[size_t(b.filter - 1)];
    if (ImGui::BeginCombo("##filter", preview.c_str())) {
      if (ImGui::Selectable("All supported", b.filter == 0)) b.filter = 0;
      for (size_t i = 0; i < supported_extensions().size(); ++i)
        if (ImGui::Selectable(supported_extensions()[i].c_str(), b.filter == int(i + 1))) b.filter = int(i + 1);
      ImGui::EndCombo();
    }
    float recent_h = doc.recent_files().empty() ? 0.0f : ImGui::GetTextLineHeightWithSpacing() *
                                                          float(2 + std::min<size_t>(doc.recent_files().size(), 5));
    float footer = ImGui::GetFrameHeightWithSpacing() + recent_h;
    if (ImGui::BeginChild("##list", ImVec2(0, -footer), true)) {
      if (!b.list_error.empty()) ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", b.list_error.c_str());
      if (b.entries.empty() && b.list_error.empty()) ImGui::TextDisabled("(no model files here)");
      std::string enter;
      for (const auto& e : b.entries) {
        std::string label = e.is_dir ? "[dir]  " + e.name + "/" : "       " + e.name;
        if (ImGui::Selectable(label.c_str(), b.selected == e.name, ImGuiSelectableFlags_AllowDoubleClick)) {
          b.selected = e.name;
          std::snprintf(b.path_buf, sizeof b.path_buf, "%s", join(b.dir, e.name).c_str());
          if (ImGui::IsMouseDoubleClicked(0)) {
            if (e.is_dir) enter = join(b.dir, e.name);
            else out.push_back(cmd::Open{join(b.dir, e.name)});
          }
        }
      }
      if (!enter.empty()) set_dir(b, enter);
    }
    ImGui::EndChild();
    if (!doc.recent_files().empty()) {
      ImGui::TextDisabled("Recent files");
      size_t n = 0;
      for (const auto& f : doc.recent_files()) {
        if (n++ == 5) break;
        if (ImGui::Selectable(f.c_str())) out.push_back(cmd::Open{f});
      }
    }
    bool can_open = !b.selected.empty();
    if (!can_open) ImGui::BeginDisabled();
    if (ImGui::Button("Open", ImVec2(120, 0))) out.push_back(cmd::Open{join(b.dir, b.selected)});
    if (!can_open) ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(120, 0))) open = false;
    ImGui::SameLine();
    ImGui::TextDisabled("%zu entries", b.entries.size());
  }
  ImGui::End();
  // Opening a file closes the browser, as a file dialog does.
  bool opened = std::any_of(out.begin(), out.end(), [](const Command& c) { return kind_of(c) == CommandKind::Open; });
  if (!open || opened) out.push_back(cmd::Panel{PanelId::FileBrowser, false});
}

}  // namespace prismcad::ui
