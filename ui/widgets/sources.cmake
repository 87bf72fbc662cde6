target_sources(gaitstudio_ui PRIVATE
)
