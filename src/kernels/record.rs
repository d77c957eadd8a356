//! GPU records written once: [`gpu_record!`](crate::gpu_record) declares a
//! `#[repr(C)]` Pod struct and, from the same field list, its WGSL struct
//! (with the fields' doc comments) and its layout (names, offsets, size),
//! so that the generated prelude ([`super::prelude`]) and the layout test
//! (`tests/gpu.rs`) cannot drift from the Rust definition. Array sizes
//! come from the Rust types' constants; a field whose kernel does vector
//! arithmetic on it names its WGSL type (`=> "vec2<f32>"`).

/// A type with a WGSL spelling of the same size and layout.
pub trait WgslType {
    /// How WGSL names it.
    fn wgsl_type() -> String;
}

impl WgslType for f32 {
    fn wgsl_type() -> String {
        "f32".into()
    }
}

impl WgslType for u32 {
    fn wgsl_type() -> String {
        "u32".into()
    }
}

impl WgslType for i32 {
    fn wgsl_type() -> String {
        "i32".into()
    }
}

impl<T: WgslType, const N: usize> WgslType for [T; N] {
    fn wgsl_type() -> String {
        format!("array<{}, {N}>", T::wgsl_type())
    }
}

/// One field of a record.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    /// Its name, the same in Rust and WGSL.
    pub name: &'static str,
    /// Its offset in the Rust struct [bytes].
    pub offset: usize,
    /// Its WGSL type.
    pub wgsl: String,
    /// Its doc comment, lines joined.
    pub doc: String,
}

/// A record's layout and documentation, as the Rust compiler lays it out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordLayout {
    /// The struct's name, the same in Rust and WGSL.
    pub name: &'static str,
    /// Its size [bytes].
    pub size: usize,
    /// Its doc comment, lines joined.
    pub doc: String,
    /// Its fields in order.
    pub fields: Vec<Field>,
}

impl RecordLayout {
    /// The WGSL struct, each field's doc as its comment.
    pub fn wgsl(&self) -> String {
        let mut out = String::new();
        for line in wrap(&self.doc, 76) {
            out.push_str(&format!("// {line}\n"));
        }
        out.push_str(&format!("struct {} {{\n", self.name));
        for f in &self.fields {
            out.push_str(&format!("    {}: {},", f.name, f.wgsl));
            if !f.doc.is_empty() {
                out.push_str(&format!(" // {}", f.doc));
            }
            out.push('\n');
        }
        out.push_str("}\n");
        out
    }
}

/// `text` in lines of at most `width` characters, broken at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 1 + word.chars().count() <= width => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// The doc lines of a struct or field, joined by spaces.
pub fn doc(lines: &[&str]) -> String {
    lines.iter().map(|l| l.trim()).collect::<Vec<_>>().join(" ")
}

/// A record that crosses to the GPU: Pod, with its WGSL twin generated.
pub trait GpuRecord: bytemuck::Pod {
    /// Its layout and docs.
    fn layout() -> RecordLayout;
}

/// Declares a GPU record: the struct (`#[repr(C)]`, Pod, Debug, Clone,
/// Copy, Default, PartialEq) and its [`GpuRecord`] implementation. Only
/// doc comments may stand on the struct and its fields.
#[macro_export]
macro_rules! gpu_record {
    (
        $(#[doc = $sdoc:literal])*
        pub struct $name:ident {
            $(
                $(#[doc = $fdoc:literal])*
                pub $field:ident : $ty:ty $(=> $wgsl:literal)?
            ),* $(,)?
        }
    ) => {
        $(#[doc = $sdoc])*
        #[repr(C)]
        #[derive(Debug, Clone, Copy, Default, PartialEq, ::bytemuck::Pod, ::bytemuck::Zeroable)]
        pub struct $name {
            $(
                $(#[doc = $fdoc])*
                pub $field: $ty,
            )*
        }

        impl $crate::kernels::record::WgslType for $name {
            fn wgsl_type() -> String {
                stringify!($name).into()
            }
        }

        impl $crate::kernels::record::GpuRecord for $name {
            fn layout() -> $crate::kernels::record::RecordLayout {
                $crate::kernels::record::RecordLayout {
                    name: stringify!($name),
                    size: ::std::mem::size_of::<$name>(),
                    doc: $crate::kernels::record::doc(&[$($sdoc),*]),
                    fields: vec![$(
                        $crate::kernels::record::Field {
                            name: stringify!($field),
                            offset: ::std::mem::offset_of!($name, $field),
                            wgsl: $crate::gpu_record!(@wgsl $ty $(, $wgsl)?),
                            doc: $crate::kernels::record::doc(&[$($fdoc),*]),
                        }
                    ),*],
                }
            }
        }
    };
    (@wgsl $ty:ty) => {
        <$ty as $crate::kernels::record::WgslType>::wgsl_type()
    };
    (@wgsl $ty:ty, $wgsl:literal) => {
        String::from($wgsl)
    };
}
