/* Load a scene file, render it, write linear EXR and tone-mapped PNG.
 *
 *   render_scene SCENE OUT.exr OUT.png [WIDTH HEIGHT]
 *
 * The scene file gives the camera, render and tone mapping settings; WIDTH and HEIGHT
 * (optional) override its image size. Prints what the render did. */
#include <coray/coray.h>
#include <stdio.h>
#include <stdlib.h>

/* Prints the failing call with coray's message (it names the bad value) and exits. */
static void check(CorayStatus status, const char* call) {
  if (status != CORAY_OK) {
    fprintf(stderr, "%s failed (status %d): %s\n", call, (int)status, coray_last_error());
    exit(1);
  }
}

static int print_progress(void* user_data, float fraction) {
  (void)user_data;
  fprintf(stderr, "\r%5.1f%%", 100.0f * fraction);
  return 0; /* non-zero would cancel */
}

int main(int argc, char** argv) {
  CorayDevice device;
  CorayScene scene;
  CorayCamera camera;
  CorayFramebuffer framebuffer;
  /* struct_size first: the library fills only what this program's structs hold. */
  CorayRenderSettings settings = {.struct_size = sizeof(CorayRenderSettings)};
  CorayTonemapDesc tonemap = {.struct_size = sizeof(CorayTonemapDesc)};
  CorayRenderStats stats = {.struct_size = sizeof(CorayRenderStats)};

  if (argc != 4 && argc != 6) {
    fprintf(stderr, "usage: %s SCENE OUT.exr OUT.png [WIDTH HEIGHT]\n", argv[0]);
    return 2;
  }
  printf("coray %s\n", coray_version());
  check(coray_device_create(NULL, &device), "coray_device_create");
  check(coray_scene_load(device, argv[1], &scene, &camera, &settings, &tonemap), "coray_scene_load");
  if (argc == 6) {
    settings.width = (uint32_t)strtoul(argv[4], NULL, 10);
    settings.height = (uint32_t)strtoul(argv[5], NULL, 10);
  }
  check(coray_framebuffer_create(device, settings.width, settings.height, 0, &framebuffer),
        "coray_framebuffer_create");
  check(coray_render(scene, camera, framebuffer, &settings, print_progress, NULL, &stats), "coray_render");
  fprintf(stderr, "\n");
  check(coray_framebuffer_write_exr(framebuffer, argv[2], CORAY_EXR_HALF), "coray_framebuffer_write_exr");
  check(coray_framebuffer_write_png(framebuffer, argv[3], &tonemap), "coray_framebuffer_write_png");
  printf("%ux%u pixels in %.3f s: %llu primary, %llu shadow, %llu secondary rays\n", settings.width,
         settings.height, stats.seconds, (unsigned long long)stats.primary_rays,
         (unsigned long long)stats.shadow_rays, (unsigned long long)stats.secondary_rays);

  coray_release(framebuffer);
  coray_release(camera);
  coray_release(scene);
  coray_release(device);
  return 0;
}
