#include "render/renderer.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iterator>

#include "core/error.h"
#include "sim/mujoco_error.h"

namespace gesture::render {

Quality ParseQuality(const std::string& name) {
  if (name == "draft") return Quality::kDraft;
  if (name == "review") return Quality::kReview;
  if (name == "final") return Quality::kFinal;
  throw Error("render.quality", "unknown quality '" + name + "'; expected draft, review or final");
}

const char* QualityName(Quality quality) {
  switch (quality) {
    case Quality::kDraft: return "draft";
    case Quality::kReview: return "review";
    case Quality::kFinal: return "final";
  }
  return "unknown";
}

QualityLook LookOf(Quality quality) {
  switch (quality) {
    // The look of the goldens: changing it moves pixel-measured strokes (docs/rendering.md, "Quality presets").
    // No reflection (40% of a frame) and the static background (sky and floor) drawn once: a third of the
    // reflected frame's cost, docs/rendering.md "Quality presets".
    case Quality::kDraft: return {.reflection = false, .static_background = true};
    // The key light's shadow at 1024, no MSAA: a third of final's cost per light, and MSAA triples llvmpipe's.
    case Quality::kReview: return {.shadows = true, .shadow_size = 1024, .shadow_lights = 1};
    case Quality::kFinal: return {.shadows = true, .shadow_size = 0, .samples = 4};
  }
  return {};
}

OsmesaContext::OsmesaContext() {
  // 24-bit depth, 8-bit stencil (MuJoCo's shadows and reflections need it).
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (ctx == nullptr) throw Error("render.context", "OSMesaCreateContextExt failed");
  context_ = ctx;
  buffer_.resize(64 * 64 * 4);
  MakeCurrent();
}

OsmesaContext::~OsmesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OsmesaContext::Release() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }

void OsmesaContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE, 64, 64)) {
    throw Error("render.context", "OSMesaMakeCurrent failed");
  }
}

namespace {

constexpr int kUnusedShadowSize = 64;

// The world body's geoms are the static part of the picture; everything else moves with the state.
bool IsStaticGeom(const mjModel* model, const mjvGeom& geom) {
  return geom.objtype == mjOBJ_GEOM && model->geom_bodyid[geom.objid] == 0;
}

// Keeps the scene's static geoms (keep_static) or the others, in their order.
void FilterGeoms(const mjModel* model, mjvScene& scene, bool keep_static) {
  int kept = 0;
  for (int g = 0; g < scene.ngeom; ++g) {
    if (IsStaticGeom(model, scene.geoms[g]) == keep_static) scene.geoms[kept++] = scene.geoms[g];
  }
  scene.ngeom = kept;
}

}  // namespace

struct Renderer::Impl {
  OsmesaContext gl;
  mjModel* model = nullptr;  // a private copy: offscreen size and quality are render settings, not physics
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  std::vector<std::pair<int, Rgba>> geom_colors;
  std::vector<unsigned char> pixels;
  // With a static background: its pixels and depth (bottom-up, as read), drawn when `background_dirty`.
  bool static_background = false;
  bool background_dirty = true;
  bool skybox = true;
  mjtByte initial_flags[mjNRNDFLAG] = {};  // scene.flags as made (Draw and DrawLabels change them)
  std::vector<unsigned char> background;
  std::vector<float> background_depth;
  std::vector<float> depth;

  ~Impl() {
    // The context may have been released on another thread; MuJoCo frees its GL objects in the current one.
    try {
      gl.MakeCurrent();
    } catch (const Error&) {
    }
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (model != nullptr) mj_deleteModel(model);
  }

  void UpdateScene(mjData* data) {
    mjv_updateScene(model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
    for (int g = 0; g < scene.ngeom; ++g) {
      mjvGeom& geom = scene.geoms[g];
      if (geom.objtype != mjOBJ_GEOM) continue;
      for (const auto& [id, rgba] : geom_colors) {
        if (geom.objid == id) std::copy(rgba.begin(), rgba.end(), geom.rgba);
      }
    }
  }

  // The static geoms and the skybox alone, read back with their depth; `data` is any state (static geoms,
  // the camera and the lights do not depend on it).
  void DrawBackground(mjData* data, const mjrRect& viewport) {
    UpdateScene(data);
    FilterGeoms(model, scene, true);
    scene.flags[mjRND_SKYBOX] = skybox ? 1 : 0;
    mjr_render(viewport, &scene, &context);
    const size_t n = static_cast<size_t>(viewport.width) * static_cast<size_t>(viewport.height);
    background.resize(n * 3);
    background_depth.resize(n);
    mjr_readPixels(background.data(), background_depth.data(), viewport, &context);
    background_dirty = false;
  }

  // Draws `data`'s frame into `pixels` (bottom-up rows).
  void Draw(mjData* data, const mjrRect& viewport) {
    if (!static_background) {
      UpdateScene(data);
      mjr_render(viewport, &scene, &context);
      glFinish();
      return;
    }
    if (background_dirty) DrawBackground(data, viewport);
    UpdateScene(data);
    FilterGeoms(model, scene, false);
    scene.flags[mjRND_SKYBOX] = 0;
    mjr_render(viewport, &scene, &context);
    glFinish();
  }

  // The segmentation pass (Renderer::RenderLabels): MuJoCo's IDCOLOR mode draws a geom in the colour segid + 1,
  // so each geom's segid is set to its geom id and mjr_render's flat colours encode the geom.
  void DrawLabels(mjData* data, const mjrRect& viewport) {
    UpdateScene(data);
    for (int g = 0; g < scene.ngeom; ++g) {
      mjvGeom& geom = scene.geoms[g];
      geom.segid = geom.objtype == mjOBJ_GEOM ? geom.objid : -1;
    }
    scene.flags[mjRND_SEGMENT] = 1;
    scene.flags[mjRND_IDCOLOR] = 1;
    mjr_render(viewport, &scene, &context);
    glFinish();
    scene.flags[mjRND_SEGMENT] = 0;
    scene.flags[mjRND_IDCOLOR] = 0;
  }

  // Reads the frame back into `pixels`; with a static background, a pixel shows a moving geom where one was
  // drawn no farther than the background's depth there (MuJoCo draws the static geoms first and tests depth
  // with GL_LEQUAL, so a tie goes to the moving geom as in the whole scene), else the background.
  void Read(const mjrRect& viewport) {
    if (!static_background) {
      mjr_readPixels(pixels.data(), nullptr, viewport, &context);
      return;
    }
    depth.resize(background_depth.size());
    mjr_readPixels(pixels.data(), depth.data(), viewport, &context);
    for (size_t i = 0; i < depth.size(); ++i) {
      if (!(depth[i] < 1.0f && depth[i] <= background_depth[i])) std::memcpy(&pixels[3 * i], &background[3 * i], 3);
    }
  }
};

Renderer::Renderer(const sim::SimModel& model, RenderParams params)
    : impl_(std::make_unique<Impl>()), params_(std::move(params)) {
  if (params_.width <= 0 || params_.height <= 0 || params_.width > 4096 || params_.height > 4096) {
    throw Error("render.size", "render size must be within 1..4096, got " + std::to_string(params_.width) + "x" +
                                   std::to_string(params_.height));
  }
  sim::InstallMujocoHandlers();
  Impl& r = *impl_;
  mjv_defaultScene(&r.scene);
  mjr_defaultContext(&r.context);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  r.model = mj_copyModel(nullptr, model.get());
  // The offscreen buffer is the frame's size (not the scene's offwidth x offheight, 1920x1080 for Haru): the
  // same pixels, and less to allocate, clear and resolve.
  r.model->vis.global.offwidth = params_.width;
  r.model->vis.global.offheight = params_.height;
  const QualityLook look = params_.look ? *params_.look : LookOf(params_.quality);
  if (look.slices > 0) r.model->vis.quality.numslices = look.slices;
  if (look.stacks > 0) r.model->vis.quality.numstacks = look.stacks;
  r.model->vis.quality.offsamples = look.samples;
  if (look.shadow_size > 0) r.model->vis.quality.shadowsize = look.shadow_size;
  // mjr_makeContext allocates the shadow map even when no shadow is drawn; without shadows keep it tiny.
  if (!look.shadows) r.model->vis.quality.shadowsize = kUnusedShadowSize;
  // Each shadow-casting light costs a depth pass and a lit pass of the scene.
  if (look.shadows && look.shadow_lights > 0) {
    int casting = 0;
    for (int i = 0; i < r.model->nlight; ++i) {
      if (r.model->light_castshadow[i] && ++casting > look.shadow_lights) r.model->light_castshadow[i] = 0;
    }
  }
  mjv_makeScene(r.model, &r.scene, 2000);
  mjr_makeContext(r.model, &r.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN) {
    throw Error("render.context", "MuJoCo could not bind its offscreen framebuffer");
  }
  r.scene.flags[mjRND_SHADOW] = look.shadows ? 1 : 0;
  r.scene.flags[mjRND_REFLECTION] = look.reflection ? 1 : 0;
  r.scene.flags[mjRND_SKYBOX] = look.skybox ? 1 : 0;
  r.skybox = look.skybox;
  std::copy(std::begin(r.scene.flags), std::end(r.scene.flags), std::begin(r.initial_flags));

  if (params_.camera == "free") {
    r.camera.type = mjCAMERA_FREE;
    mjv_defaultFreeCamera(r.model, &r.camera);
  } else {
    const int id = mj_name2id(r.model, mjOBJ_CAMERA, params_.camera.c_str());
    if (id < 0) {
      std::string names = "free";
      for (int i = 0; i < r.model->ncam; ++i) {
        const char* n = mj_id2name(r.model, mjOBJ_CAMERA, i);
        if (n != nullptr) names += std::string(", ") + n;
      }
      throw Error("render.camera", "unknown camera '" + params_.camera + "'; the model has: " + names,
                  {.file = model.path()});
    }
    r.camera.type = mjCAMERA_FIXED;
    r.camera.fixedcamid = id;
  }
  // The background is static only while nothing that moves changes it (QualityLook::static_background).
  bool fixed_view = params_.camera == "free" || (r.model->cam_bodyid[r.camera.fixedcamid] == 0 &&
                                                 r.model->cam_mode[r.camera.fixedcamid] == mjCAMLIGHT_FIXED);
  for (int i = 0; i < r.model->nlight; ++i) {
    if (r.model->light_bodyid[i] != 0 || r.model->light_mode[i] != mjCAMLIGHT_FIXED) fixed_view = false;
  }
  r.static_background = look.static_background && !look.shadows && !look.reflection && look.samples == 0 && fixed_view;
  r.pixels.resize(static_cast<size_t>(params_.width) * static_cast<size_t>(params_.height) * 3);
}

Renderer::~Renderer() = default;

void Renderer::SetGeomColor(const std::string& geom_name, const Rgba& rgba) {
  const int id = mj_name2id(impl_->model, mjOBJ_GEOM, geom_name.c_str());
  if (id < 0) throw Error("render.unknown_geom", "the model has no geom named '" + geom_name + "'");
  if (impl_->model->geom_bodyid[id] == 0) impl_->background_dirty = true;  // a static geom's colour changes
  for (auto& entry : impl_->geom_colors) {
    if (entry.first == id) {
      entry.second = rgba;
      return;
    }
  }
  impl_->geom_colors.emplace_back(id, rgba);
}

void Renderer::ClearGeomColors() {
  for (const auto& entry : impl_->geom_colors) {
    if (impl_->model->geom_bodyid[entry.first] == 0) impl_->background_dirty = true;
  }
  impl_->geom_colors.clear();
}

bool Renderer::static_background() const { return impl_->static_background; }

void Renderer::WarmUpAndRelease() {
  Impl& r = *impl_;
  r.gl.MakeCurrent();
  mjData* data = mj_makeData(r.model);
  if (data == nullptr) throw Error("render.context", "mj_makeData failed");
  const int home = mj_name2id(r.model, mjOBJ_KEY, "home");
  if (home >= 0) mj_resetDataKeyframe(r.model, data, home);
  mj_forward(r.model, data);
  const mjrRect viewport = {0, 0, params_.width, params_.height};
  r.Draw(data, viewport);
  r.Read(viewport);
  mj_deleteData(data);
  r.gl.Release();
}

void Renderer::Release() { impl_->gl.Release(); }

void Renderer::Reset() {
  ClearGeomColors();
  std::copy(std::begin(impl_->initial_flags), std::end(impl_->initial_flags), std::begin(impl_->scene.flags));
  times_ = {};
}

image::Image Renderer::Render(sim::SimState& state) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  Impl& r = *impl_;
  r.gl.MakeCurrent();
  const mjrRect viewport = {0, 0, params_.width, params_.height};
  r.Draw(state.data(), viewport);  // glFinish: the drawing completes here, so that Read times only the read-back
  const auto t1 = Clock::now();
  r.Read(viewport);
  // MuJoCo returns rows bottom-up.
  image::Image image(params_.width, params_.height);
  const size_t stride = static_cast<size_t>(params_.width) * 3;
  for (int y = 0; y < params_.height; ++y) {
    std::memcpy(image.row(y), r.pixels.data() + static_cast<size_t>(params_.height - 1 - y) * stride, stride);
  }
  const auto t2 = Clock::now();
  times_.draw_s += std::chrono::duration<double>(t1 - t0).count();
  times_.readback_s += std::chrono::duration<double>(t2 - t1).count();
  ++times_.frames;
  return image;
}

image::LabelImage Renderer::RenderLabels(sim::SimState& state, int factor) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int width = factor > 0 ? params_.width / factor : 0;
  const int height = factor > 0 ? params_.height / factor : 0;
  if (width <= 0 || height <= 0) {
    throw Error("render.size", "a label factor of " + std::to_string(factor) + " leaves no pixel of " +
                                   std::to_string(params_.width) + "x" + std::to_string(params_.height));
  }
  Impl& r = *impl_;
  if (r.model->ngeom >= 0xFFFF) {
    throw Error("render.labels", "the model has " + std::to_string(r.model->ngeom) + " geoms; labels hold 65534");
  }
  r.gl.MakeCurrent();
  const mjrRect viewport = {0, 0, width, height};
  r.DrawLabels(state.data(), viewport);
  std::vector<unsigned char> rgb(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
  mjr_readPixels(rgb.data(), nullptr, viewport, &r.context);
  image::LabelImage labels(width, height);
  for (int y = 0; y < height; ++y) {
    const unsigned char* in = rgb.data() + static_cast<size_t>(height - 1 - y) * static_cast<size_t>(width) * 3;
    uint16_t* out = labels.labels.data() + static_cast<size_t>(y) * static_cast<size_t>(width);
    for (int x = 0; x < width; ++x) out[x] = static_cast<uint16_t>(in[3 * x] | (in[3 * x + 1] << 8));
  }
  times_.labels_s += std::chrono::duration<double>(Clock::now() - t0).count();
  ++times_.label_frames;
  return labels;
}

}  // namespace gesture::render
