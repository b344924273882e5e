// Exceptions in the fully static executables without the frame registry (start-up, issue 14;
// apps/twistfit/CMakeLists.txt links them with -Wl,--wrap=__register_frame_info,
// --wrap=__deregister_frame_info and --eh-frame-hdr).
//
// Why: in a -static link, GCC's crtbeginT.o registers the whole .eh_frame with libgcc's unwinder
// at start (__register_frame_info), and the first exception thrown then sorts every FDE of the
// 12 MB of code (init_object, frame_heapsort): 78-80 M instructions, ~10 ms, for `predict --help`
// (CLI11 throws for --help), every usage error and every failed sample. Without the registration
// the unwinder finds FDEs the way it does in a dynamic executable: glibc's _dl_find_object hands
// it the binary search table of PT_GNU_EH_FRAME (.eh_frame_hdr, which a static link only gets
// with --eh-frame-hdr). `predict --help` 80 M -> 0.58 M instructions. The wrappers replace the
// calls of crtbeginT.o (its registration and its deregistration at exit) and nothing else: no
// other code of the executable registers frames.
extern "C" void __wrap___register_frame_info(const void* /*begin*/, void* /*object*/) {}
extern "C" void* __wrap___deregister_frame_info(const void* /*begin*/) { return nullptr; }
