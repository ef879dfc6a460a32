# LCM message types (later issue).
