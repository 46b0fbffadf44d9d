#include "render/renderer.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cstring>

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
    case Quality::kDraft: return {};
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

void OsmesaContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE, 64, 64)) {
    throw Error("render.context", "OSMesaMakeCurrent failed");
  }
}

constexpr int kUnusedShadowSize = 64;

struct Renderer::Impl {
  OsmesaContext gl;
  mjModel* model = nullptr;  // a private copy: offscreen size and quality are render settings, not physics
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  std::vector<std::pair<int, Rgba>> geom_colors;
  std::vector<unsigned char> pixels;

  ~Impl() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (model != nullptr) mj_deleteModel(model);
  }
};

Renderer::Renderer(const sim::SimModel& model, RenderParams params) : impl_(std::make_unique<Impl>()), params_(std::move(params)) {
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
  const QualityLook look = LookOf(params_.quality);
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
  r.scene.flags[mjRND_SKYBOX] = 1;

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
  r.pixels.resize(static_cast<size_t>(params_.width) * static_cast<size_t>(params_.height) * 3);
}

Renderer::~Renderer() = default;

void Renderer::SetGeomColor(const std::string& geom_name, const Rgba& rgba) {
  const int id = mj_name2id(impl_->model, mjOBJ_GEOM, geom_name.c_str());
  if (id < 0) throw Error("render.unknown_geom", "the model has no geom named '" + geom_name + "'");
  for (auto& entry : impl_->geom_colors) {
    if (entry.first == id) {
      entry.second = rgba;
      return;
    }
  }
  impl_->geom_colors.emplace_back(id, rgba);
}

void Renderer::ClearGeomColors() { impl_->geom_colors.clear(); }

image::Image Renderer::Render(sim::SimState& state) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  Impl& r = *impl_;
  r.gl.MakeCurrent();
  mjv_updateScene(r.model, state.data(), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  for (int g = 0; g < r.scene.ngeom; ++g) {
    mjvGeom& geom = r.scene.geoms[g];
    if (geom.objtype != mjOBJ_GEOM) continue;
    for (const auto& [id, rgba] : r.geom_colors) {
      if (geom.objid == id) std::copy(rgba.begin(), rgba.end(), geom.rgba);
    }
  }
  const mjrRect viewport = {0, 0, params_.width, params_.height};
  mjr_render(viewport, &r.scene, &r.context);
  glFinish();  // the drawing completes here, so that the read-back below times only the read-back
  const auto t1 = Clock::now();
  mjr_readPixels(r.pixels.data(), nullptr, viewport, &r.context);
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

}  // namespace gesture::render
