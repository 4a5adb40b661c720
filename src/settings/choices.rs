//! The named choices of the render settings: each an enum whose variants
//! have one spelling, shared by the command line, scene files and the
//! viewer (`choice!` writes `ALL`, `name`, `parse` and `names` once for
//! all of them).

/// A setting with named values (the command line parses each through
/// `parse_choice`).
pub trait Choice: Sized + Copy + 'static {
    /// What the setting is, for messages ("a shadow technique").
    const WHAT: &'static str;
    fn parse(s: &str) -> Option<Self>;
    fn names() -> String;
    fn name(self) -> &'static str;
    /// Every value in order (the viewer cycles them).
    fn all() -> &'static [Self];
}

/// Parse a named value, or say which names there are.
pub fn parse_choice<T: Choice>(s: &str) -> Result<T, String> {
    T::parse(s).ok_or_else(|| format!("`{s}` is not {}: use one of {}", T::WHAT, T::names()))
}

/// `Choice` for an enum with `ALL`, `name` and `parse` of its own.
macro_rules! impl_choice {
    ($name:ty, $what:literal) => {
        impl Choice for $name {
            const WHAT: &'static str = $what;
            fn parse(s: &str) -> Option<Self> {
                <$name>::parse(s)
            }
            fn names() -> String {
                Self::all().iter().map(|v| v.name()).collect::<Vec<_>>().join(", ")
            }
            fn name(self) -> &'static str {
                <$name>::name(self)
            }
            fn all() -> &'static [Self] {
                &<$name>::ALL
            }
        }
    };
}

impl_choice!(crate::scene::lighting::Model, "a lighting model");
impl_choice!(crate::scene::color::Gamut, "a gamut mapping");
impl_choice!(crate::scene::stereo::StereoOutput, "a stereo output");

/// An enum of named choices: `ALL` in order, `name()`, `parse()` and the
/// comma-separated `names()` for error messages, and its `Choice`.
macro_rules! choice {
    ($(#[$meta:meta])* $name:ident ($what:literal) { $($(#[$vmeta:meta])* $variant:ident = $text:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vmeta])* $variant),+
        }

        impl $name {
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }

            pub fn parse(s: &str) -> Option<$name> {
                Self::ALL.iter().copied().find(|v| v.name() == s)
            }

            /// The spellings, comma-separated, for error messages.
            pub fn names() -> String {
                Self::ALL.iter().map(|v| v.name()).collect::<Vec<_>>().join(", ")
            }
        }

        impl_choice!($name, $what);
    };
}

choice! {
    /// How lights cast shadows (`[render] shadows`, `--shadows`).
    Shadows ("a shadow technique") {
        /// Every light reaches every surface facing it.
        None = "none",
        /// Stencil shadow volumes, depth fail (Carmack's reverse).
        Volumes = "volumes",
        /// Stencil shadow volumes counted depth pass: wrong where the camera
        /// stands inside a volume; kept for the lecture's comparison.
        VolumesDepthPass = "volumes-depth-pass",
        /// Shadow maps: a depth image rendered from each light, compared.
        Maps = "maps",
    }
}

choice! {
    /// How a surface's normal and lighting vary across a triangle (lecture
    /// section 55; `[render] shading`, `--shading`).
    Shading ("a shading method") {
        /// Vertex normals interpolated, lit per pixel.
        Phong = "phong",
        /// Lit at the vertices, the irradiance interpolated (Mach bands show).
        Gouraud = "gouraud",
        /// The face's own normal, lit per pixel: facets show.
        Flat = "flat",
    }
}

choice! {
    /// Which path shades the opaque objects (`[render] path`, `--path`).
    RenderPath ("a rendering path") {
        /// Each object shaded as it is drawn (blended objects always are).
        Forward = "forward",
        /// A G-buffer pass, then one lighting pass over its pixels (lecture
        /// section 52).
        Deferred = "deferred",
        /// The lecture's CPU pipeline (`software/`): no Vulkan at all.
        Software = "software",
        /// Whitted ray tracing in compute (lecture section 57, `raytrace/`):
        /// shadow rays, mirrors, glass.
        Raytrace = "raytrace",
        /// A progressive path tracer in compute (`raytrace/pathtrace`):
        /// Lambertian surfaces, emitters by next-event estimation,
        /// accumulating over frames.
        Pathtrace = "pathtrace",
    }
}

choice! {
    /// How the software path decides what each pixel sees (lecture
    /// section 39; `[render] visibility`, `--visibility`).
    Visibility ("a visibility algorithm") {
        /// A depth per pixel, the nearest fragment kept.
        Zbuffer = "zbuffer",
        /// Painter's depth sort with the overlap tests, split where they fail.
        Painter = "painter",
        /// A BSP tree of the scene, traversed back to front from the eye.
        Bsp = "bsp",
        /// All polygons a scan line at a time, a one-line depth buffer.
        Scanline = "scanline",
    }
}

choice! {
    /// The picture `umbra render` makes (`--style`).
    Style ("a style") {
        /// The renderer's shaded image.
        Shaded = "shaded",
        /// A hidden-line drawing (`software::hidden_lines`).
        Lines = "lines",
    }
}

choice! {
    /// What a hidden-line drawing does with the hidden lines (`--hidden`).
    Hidden ("a way to draw hidden lines") {
        /// Left out.
        None = "none",
        /// Drawn dashed and grey, under the visible ones.
        Dashed = "dashed",
    }
}

choice! {
    /// Where the deferred lighting pass takes each pixel's world position
    /// from (`[render] position`, `--position`).
    PositionSource ("a position source") {
        /// Reconstructed from the depth buffer through (PV)⁻¹ (section 52).
        Depth = "depth",
        /// Written by the G-buffer pass into an RGBA32F attachment of its own.
        Stored = "stored",
    }
}

choice! {
    /// What shadow volumes do with a casting mesh that is not a closed
    /// 2-manifold (`[render] open_casters`).
    OpenCasters ("an open-caster rule") {
        /// Refuse it, naming it and its open and non-manifold edges.
        Refuse = "refuse",
        /// Give each of its faces the lecture's elementary volume (the face,
        /// a quad per edge, a far cap): right for any set of faces, at three
        /// quads a face instead of one per silhouette edge.
        Faces = "faces",
    }
}

choice! {
    /// Which image the display shows (`--show`, the viewer's Tab).
    Show ("a view") {
        /// The tonemapped radiance.
        Final = "final",
        /// The depth buffer as eye-space distance (the shading passes are
        /// then culled: nothing reads their output).
        Depth = "depth",
        /// The deferred G-buffer's attachments, as colours.
        Albedo = "albedo",
        Normal = "normal",
        Material = "material",
        Emissive = "emissive",
        /// Object ids in false colour.
        Id = "id",
    }
}

choice! {
    /// Arbitrary output variables: the deferred path's G-buffer attachments,
    /// its depth and the world position (`--aov`; `render/aov.rs` decodes them).
    Aov ("an AOV") {
        Albedo = "albedo",
        Normal = "normal",
        /// The scratch direction of the anisotropic models (x, y, z).
        Scratch = "scratch",
        Material = "material",
        Emissive = "emissive",
        Model = "model",
        Id = "id",
        Depth = "depth",
        Position = "position",
    }
}

impl Shadows {
    /// Whether this is one of the stencil shadow-volume techniques.
    pub fn volumes(self) -> bool {
        matches!(self, Shadows::Volumes | Shadows::VolumesDepthPass)
    }
}

impl Show {
    /// Whether this view shows a G-buffer attachment (the deferred path's).
    pub fn is_attachment(self) -> bool {
        !matches!(self, Show::Final | Show::Depth)
    }
}

impl Aov {
    /// A comma-separated list, e.g. `albedo,normal,depth`, each once.
    pub fn parse_list(s: &str) -> Result<Vec<Aov>, String> {
        let mut out = Vec::new();
        for name in s.split(',').map(str::trim) {
            let aov =
                Aov::parse(name).ok_or_else(|| format!("`{name}` is not an AOV: use some of {}", Aov::names()))?;
            if !out.contains(&aov) {
                out.push(aov);
            }
        }
        Ok(out)
    }
}
