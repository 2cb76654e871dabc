//! Tells the tests which SIMD features the machine that builds them has
//! (`host_avx`, `host_avx2`, `host_avx512f`), so that a test of a feature the
//! CPU lacks is ignored, with its reason, instead of passing without
//! comparing anything. A cross build sets none of them.
fn main() {
    println!("cargo:rustc-check-cfg=cfg(host_avx, host_avx2, host_avx512f)");
    println!("cargo:rerun-if-changed=build.rs");
    let native = std::env::var("HOST").ok() == std::env::var("TARGET").ok();
    #[cfg(target_arch = "x86_64")]
    if native {
        for (feature, cfg) in [
            (std::arch::is_x86_feature_detected!("avx"), "host_avx"),
            (std::arch::is_x86_feature_detected!("avx2"), "host_avx2"),
            (
                std::arch::is_x86_feature_detected!("avx512f"),
                "host_avx512f",
            ),
        ] {
            if feature {
                println!("cargo:rustc-cfg={cfg}");
            }
        }
    }
    let _ = native;
}
