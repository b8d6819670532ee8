//! Soils as Bevy assets, loaded from the `terramech` TOML soil files.

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;

/// A soil loaded from a `.soil.toml` file (the format of `terramech::file`).
#[derive(Asset, TypePath, Debug, Clone)]
pub struct SoilAsset(pub terramech::Soil);

/// Loads `.soil.toml` files into [`SoilAsset`]s; a malformed or invalid
/// file fails to load with the message naming the problem.
#[derive(Default, TypePath)]
pub struct SoilAssetLoader;

impl AssetLoader for SoilAssetLoader {
    type Asset = SoilAsset;
    type Settings = ();
    type Error = terramech::file::SoilFileError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<SoilAsset, Self::Error> {
        let path = load_context.path().to_string();
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).await.map_err(|source| {
            terramech::file::SoilFileError::Io {
                path: path.clone(),
                source,
            }
        })?;
        let text = String::from_utf8(bytes).map_err(|_| terramech::file::SoilFileError::Parse {
            path: path.clone(),
            message: "not UTF-8 text".to_owned(),
        })?;
        terramech::Soil::from_toml(&text)
            .map(SoilAsset)
            .map_err(|e| match e {
                terramech::file::SoilFileError::Parse { message, .. } => {
                    terramech::file::SoilFileError::Parse { path, message }
                }
                other => other,
            })
    }

    fn extensions(&self) -> &[&str] {
        &["soil.toml"]
    }
}
