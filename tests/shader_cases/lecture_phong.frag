precision highp float;
uniform vec3 light_position;
vec3 PhongReflection( vec3 C, vec3 L, vec3 N, vec3 V )
{
    float ka = 0.3;
    float kd = 0.5;
    float ks = 0.8;
    float n = 50.0;
    vec3 R = reflect( -L, N );
    float dd = max( dot( N, L ), 0.0 );
    float ds = pow( max( dot( R, V ), 0.0 ), n );
    if ( dd <= 0.0 ) { ds = 0.0; }
    float Ia = ka;
    float Id = kd * dd;
    float Is = ks * ds;
    return C * ( Ia + Id + Is );
}
void main()
{
    vec3 C = vec3( 1.0, 0.5, 0.25 );
    vec3 L = normalize( light_position - vec3( gl_FragCoord.xy - 0.5, 0.0 ) );
    vec3 N = vec3( 0.0, 0.0, 1.0 );
    vec3 V = vec3( 0.0, 0.0, 1.0 );
    gl_FragColor = vec4( PhongReflection( C, L, N, V ), 1.0 );
}
// uniform: light_position = (5.0, 5.0, 5.0)
// expect: gl_FragColor = (0.588675135, 0.294337567, 0.147168784, 1.0)
