// Module render: off-screen OSMesa rendering, the ffmpeg video writer, and the fixed-step playback loop.
// Off-screen rendering of a SimState with OSMesa (no display needed): one OsmesaContext per Renderer, MuJoCo's
// mjrContext on top, frames read back as top-down RGB Images.
//
//   gesture::render::Renderer renderer(model, {.width = 640, .height = 480, .camera = "three_quarter",
//                                              .quality = gesture::render::Quality::kReview});
//   renderer.SetGeomColor("left_eye_screen", {0.2f, 0.9f, 1.0f, 1.0f});   // per-frame overrides
//   gesture::image::Image frame = renderer.Render(state);
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "image/image.h"
#include "image/label_image.h"
#include "sim/sim.h"

namespace gesture::render {

enum class Quality {
  kDraft,   // no shadows, no reflection, no MSAA, the static background drawn once: fastest, for timing checks,
            // quick looks and goldens
  kReview,  // the key light's shadow (1024 map), reflection, no MSAA: the best look faster than real time
  kFinal,   // every light's shadow at the scene's map size, reflection, 4x MSAA: the slowest, for videos to show
};
Quality ParseQuality(const std::string& name);  // "draft" | "review" | "final"; throws Error "render.quality"
const char* QualityName(Quality quality);

// What a quality turns on (docs/rendering.md, "Quality presets").
struct QualityLook {
  bool shadows = false;
  int shadow_size = 0;     // shadow map size; 0: the scene's <quality shadowsize>
  int shadow_lights = 0;   // with shadows: only the scene's first N shadow-casting lights cast them; 0: all
  int samples = 0;         // MSAA samples of the offscreen buffer (0: none)
  bool reflection = true;  // the floor's mirror image of the robot (MuJoCo draws the scene twice for it)
  bool skybox = true;
  int slices = 0;  // tessellation of spheres, ellipsoids, capsules, cylinders (mjVisual numslices); 0: the scene's
  int stacks = 0;  // and their numstacks; 0: the scene's
  // Draw the static part of the picture (the world body's geoms and the skybox) once, and each frame only the
  // moving geoms, composited over it by depth: the same pixels as drawing everything every frame (tested byte
  // for byte), at a third of the cost. Only where nothing moving changes the static part: no shadows, no
  // reflection, no MSAA, a fixed world camera and fixed world lights; otherwise ignored (every frame is drawn
  // whole, Renderer::static_background() says which).
  bool static_background = false;
};
QualityLook LookOf(Quality quality);

struct RenderParams {
  int width = 640;
  int height = 480;
  std::string camera = "three_quarter";  // a named camera of the model, or "free" for the default free camera
  Quality quality = Quality::kDraft;
  std::optional<QualityLook> look;  // replaces LookOf(quality) when set (comparisons of looks, tests)
};

using Rgba = std::array<float, 4>;

// RAII over an OSMesa context and its (small) default framebuffer; rendering itself goes to MuJoCo's
// offscreen framebuffer object, sized by the model's offwidth/offheight.
class OsmesaContext {
 public:
  OsmesaContext();
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  void MakeCurrent();
  void Release();  // no context current on this thread (another thread may then make this one current)

 private:
  void* context_ = nullptr;  // OSMesaContext
  std::vector<unsigned char> buffer_;
};

class Renderer {
 public:
  // Throws Error "render.context" when OSMesa or MuJoCo's GL setup fails, "render.camera" for an unknown camera.
  Renderer(const sim::SimModel& model, RenderParams params);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RenderParams& params() const { return params_; }
  // Whether frames are composited over a static background drawn once (QualityLook::static_background).
  bool static_background() const;

  // Draws one frame of the scene's home keyframe (or its initial state) and throws it away, so that llvmpipe
  // compiles its shaders now (the first frame costs several frames' time) and the static background is drawn;
  // not counted in times(). Then releases the GL context from this thread: a renderer made and warmed on one
  // thread (while the job does other work) renders on another (Render makes its context current).
  void WarmUpAndRelease();
  // No GL context current on this thread, so that another thread may render with this renderer next.
  void Release();
  // Back to the state of a renderer just made, for a later render (a pool of renderers): no geom colour
  // overrides, the scene's render flags of the look, times() zero. The static background is kept (redrawn when a
  // cleared override was on a static geom); the shaders stay compiled.
  void Reset();

  // Where Render's time went, summed over the frames rendered since made or Reset (steady clock, this thread).
  struct Times {
    double draw_s = 0.0;      // mjv_updateScene, the colour overrides, mjr_render and glFinish (llvmpipe's
                              // rasterizer threads work during it)
    double readback_s = 0.0;  // mjr_readPixels (the MSAA resolve with samples) and the flip to top-down rows
    long frames = 0;
    double labels_s = 0.0;  // RenderLabels: drawing and reading back
    long label_frames = 0;
  };
  const Times& times() const { return times_; }

  // Colour override for a geom (e.g. the eye screens), applied to every following frame until cleared.
  // Throws Error "render.unknown_geom".
  void SetGeomColor(const std::string& geom_name, const Rgba& rgba);
  void ClearGeomColors();

  image::Image Render(sim::SimState& state);

  // A segmentation render of the same view at (width / factor) x (height / factor): each pixel holds the MuJoCo
  // geom id + 1 of the geom seen there, 0 where no geom is. Flat colours, no lighting, textures, shadows or
  // reflection, so a pixel's label depends only on the geometry. Counted in times().labels_s. Throws Error
  // "render.size" when the factor leaves no pixel, "render.labels" when the model has more geoms than a label
  // holds.
  image::LabelImage RenderLabels(sim::SimState& state, int factor = 1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderParams params_;
  Times times_;
};

}  // namespace gesture::render
